#pragma once
/// \file horizon_curve.hpp
/// Theoretical horizon curves: a horizon bound of horizon.hpp evaluated over a range of one of its
/// inputs, e.g. the seed's N_vbar against c = c_e + c_delta (its Fig. 1) or N_KA against the tail
/// length M. A suite declares them in [[studies.curve]]; the sweep writes each as curves/LABEL.csv.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/horizon.hpp"
#include "tcbench/io/toml_error.hpp"

namespace tcbench {

/// The kinds of curve: N_vbar of the seed's Theorem 5 against c = c_e + c_delta, and N_KA(M) of the
/// finite tail against the tail length M.
inline constexpr std::string_view kSeedHorizonVsC = "seed_horizon_vs_c";
inline constexpr std::string_view kKaHorizonVsTail = "ka_horizon_vs_tail";

/// Where a curve takes its constants from: a trained terminal's certificate ([[studies.curve]]
/// `certificate = { system = ..., terminal = ... }`), read when the sweep has trained it.
struct CurveCertificateSource {
  std::string system;    ///< system label
  std::string terminal;  ///< terminal label
};

/// One [[studies.curve]]: a theoretical horizon curve. Its constants are given in the file (then the
/// curve is evaluated at parse time, so a point outside the formula's domain is a suite error) or
/// taken from a certificate (then the sweeper evaluates it after training).
struct CurveSpec {
  /// "seed_horizon_vs_c": N_vbar of the seed's Theorem 5 against c = c_e + c_delta
  /// (horizon::seed_horizon); "ka_horizon_vs_tail": N_KA(M) of theory §4.3 against the tail length M
  /// (horizon::ka_horizon).
  std::string kind;
  std::string label;  ///< unique among the curves; defaults to `kind`
  /// x values: c (seed_horizon_vs_c) or tail lengths M (ka_horizon_vs_tail, integers).
  std::vector<double> x;
  std::optional<CurveCertificateSource> certificate;
  /// seed_horizon_vs_c: gamma, epsilon, vbar; ka_horizon_vs_tail: C, rho, epsilon, vbar.
  double gamma = 0.0;
  double C = 0.0;
  double rho = 0.0;
  double epsilon = 0.0;
  double vbar = 0.0;
  /// seed_horizon_vs_c: the readings to plot, in the order A, B ("both" gives both).
  std::vector<horizon::Reading> readings;
  SourceLocation location;
};

/// A curve's table: the header (x column, then one column per series) and rows of numbers. Throws
/// tcbench::Error when a point lies outside the formula's domain. With `constants` (a certificate's
/// name -> value), the curve's constants are taken from there and a missing one throws.
struct CurveTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
CurveTable evaluate_curve(const CurveSpec& curve);
CurveTable evaluate_curve(const CurveSpec& curve, const std::map<std::string, double>& constants);

}  // namespace tcbench
