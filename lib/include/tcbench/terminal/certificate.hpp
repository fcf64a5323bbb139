#pragma once
/// \file terminal/certificate.hpp
/// What a trained strategy certifies: its named constants (c_e, c_delta, gamma, epsilon, C, rho, ...),
/// each with how it was obtained, the theoretical minimal stabilising horizon they imply, and
/// self-checks evaluated on samples.
///
/// Where each field goes (a user's strategy's certificate exactly like a built-in's; docs/metrics.md,
/// docs/report.md):
///  * constants: one certificates.csv column per name (the union over the suite's certificates,
///    empty where a strategy has no such constant) and one row each of the report's certificate table;
///    a [[studies.curve]] with `certificate = {...}` reads gamma, epsilon and vbar (seed kind) or C, rho,
///    epsilon and vbar (KA kind) by these names. Names are free, but a name ending in `_s` is read as
///    a time (docs/metrics.md), so keep that suffix for seconds.
///  * horizon: certificates.csv `horizon`; horizons.csv `theoretical_horizon` and `conservatism`
///    (theoretical / empirical); the report's horizon table and its theoretical-vs-empirical figure.
///    Leave it empty where the theory gives none, and say why in horizon_source.
///  * horizon_source: certificates.csv and the report's certificate table, verbatim.
///  * checks: certificates.csv `checks_passed` (all passed) and the report's certificate table; each
///    check's name, margin and detail are kept with the certificate (`tcbench train`, terminal files).
///  * strategy: the strategy's registered name.

#include <optional>
#include <string>
#include <vector>

namespace tcbench {

struct CertificateConstant {
  std::string name;
  double value = 0.0;
  /// How it was obtained, e.g. "max over 1000 evaluation samples".
  std::string how;
};

struct SelfCheck {
  std::string name;
  bool passed = false;
  /// Worst margin over the samples: >= 0 means the inequality held everywhere.
  double worst_margin = 0.0;
  std::string detail;
};

struct Certificate {
  std::string strategy;
  std::vector<CertificateConstant> constants;
  /// Theoretical minimal stabilising horizon; empty where the theory gives none.
  std::optional<int> horizon;
  /// The formula or reading that produced `horizon`, e.g. "N_KA(M), theory §4.3".
  std::string horizon_source;
  std::vector<SelfCheck> checks;

  void set(const std::string& name, double value, std::string how = {});
  [[nodiscard]] std::optional<double> get(const std::string& name) const;
  /// Every check passed (add_common_checks makes "the horizon bound applies" one of them).
  [[nodiscard]] bool checks_passed() const;
  /// The names of the failed checks, in order.
  [[nodiscard]] std::vector<std::string> failed_checks() const;
};

}  // namespace tcbench
