#include "tcbench/terminal/value_bound_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"

namespace tcbench {
namespace {

constexpr double kAllowance = 1e-6;  // relative; the OCP solves are accurate to about 1e-8

// The largest V_k(x) / l(x, 0) over the points at one horizon k, and where.
struct HorizonRatios {
  int horizon = 0;
  double max_ratio = -std::numeric_limits<double>::infinity();
  Eigen::Index at = -1;
  int solves = 0;
  int failures = 0;
};

// k = 0: V_f itself.
HorizonRatios terminal_ratios(const Problem& problem, const TerminalCost& vf, const Matrix& points) {
  HorizonRatios r;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const double ratio = vf.value(points.col(j)) / problem.cost.state_part(points.col(j));
    ++r.solves;
    // A non-finite V_f is no bound at all: it counts as a failure, not as a ratio.
    if (!std::isfinite(ratio)) {
      ++r.failures;
    } else if (ratio > r.max_ratio) {
      r.max_ratio = ratio;
      r.at = j;
    }
  }
  return r;
}

// k >= 1 by OCP solves; parallel over horizons, each task solving every point with its thread's solver
// (consecutive solves share the horizon, so Ipopt reuses its structures).
std::vector<HorizonRatios> solved_ratios(const Problem& problem, const TerminalCost& vf,
                                         const Matrix& points) {
  std::vector<HorizonRatios> out(kValueCheckHorizons.size());
  tbb::enumerable_thread_specific<std::unique_ptr<IpoptOcpSolver>> solvers;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      auto& solver = solvers.local();
                      if (!solver) solver = std::make_unique<IpoptOcpSolver>();
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        HorizonRatios& h = out[i];
                        h.horizon = kValueCheckHorizons[i];
                        for (Eigen::Index j = 0; j < points.cols(); ++j) {
                          const Vector x = points.col(j);
                          const OcpSolution sol = solver->solve(problem, vf, x, h.horizon);
                          ++h.solves;
                          const double ratio = sol.objective / problem.cost.state_part(x);
                          if (!is_usable(sol.status) || !std::isfinite(ratio)) {
                            ++h.failures;
                          } else if (ratio > h.max_ratio) {
                            h.max_ratio = ratio;
                            h.at = j;
                          }
                        }
                      }
                    });
  return out;
}

std::string point_text(const Matrix& points, Eigen::Index j) {
  std::vector<std::string> parts;
  for (Eigen::Index i = 0; i < points.rows(); ++i) parts.push_back(fmt::format("{:.4g}", points(i, j)));
  return fmt::format("({})", fmt::join(parts, ", "));
}

// Why the check does not apply, or nothing.
std::optional<std::string> not_applicable(const Certificate& cert) {
  if (!cert.horizon)
    return fmt::format("{}: the certificate gives no theoretical horizon", kNotCheckedPrefix);
  if (!cert.get("gamma") || !cert.get("epsilon"))
    return fmt::format(
        "{}: the certificate has no constants gamma and epsilon (its bound takes no single gamma on B_eps)",
        kNotCheckedPrefix);
  return std::nullopt;
}

}  // namespace

void add_value_bound_check(const Problem& problem, const TerminalCost& vf, Certificate& cert) {
  const char* name = "gamma_bounds_value_functions";
  if (const auto why = not_applicable(cert)) {
    cert.audits.push_back({name, true, 0.0, *why});
    return;
  }
  const double gamma = *cert.get("gamma"), eps = *cert.get("epsilon");
  if (!(eps > 0.0) || !std::isfinite(eps) || Eigen::LLT<Matrix>(problem.cost.Q()).info() != Eigen::Success) {
    cert.audits.push_back(
        {name, false, -std::numeric_limits<double>::infinity(),
         fmt::format("B_eps = {{x'Qx <= {}}} is not a bounded ball with points to check", eps)});
    return;
  }
  const Matrix unit =
      lqr_local::unit_ellipsoid_probes(problem.cost, Matrix::Zero(problem.nu(), problem.nx()),
                                       kValueCheckPoints, kValueCheckSeed, /*extremal=*/false);
  const Matrix points = std::sqrt(eps) * unit;
  std::vector<HorizonRatios> all{terminal_ratios(problem, vf, points)};
  for (HorizonRatios& h : solved_ratios(problem, vf, points)) all.push_back(h);
  const HorizonRatios* worst = nullptr;
  int solves = 0, failures = 0;
  for (const HorizonRatios& h : all) {
    solves += h.solves;
    failures += h.failures;
    if (h.at >= 0 && (worst == nullptr || h.max_ratio > worst->max_ratio)) worst = &h;
  }
  const std::string horizons = fmt::format("0, {}", fmt::join(kValueCheckHorizons, ", "));
  if (worst == nullptr) {
    cert.audits.push_back(
        {name, false, -std::numeric_limits<double>::infinity(),
         fmt::format("no usable value at {} points of B_eps and N' = {}", points.cols(), horizons)});
    return;
  }
  cert.set(
      kValueRatioMax, worst->max_ratio,
      fmt::format("max of V_N'(x) / l(x, 0) over {} random points of B_eps and N' = {} (OCP solves with V_f; "
                  "docs/theory.md §8.3)",
                  points.cols(), horizons));
  cert.set(kValueRatioHorizon, worst->horizon, "the N' at which value_ratio_max was found");
  const bool bounded = worst->max_ratio <= gamma * (1.0 + kAllowance);
  cert.audits.push_back(
      {name, bounded && failures == 0, (gamma - worst->max_ratio) / gamma,
       fmt::format(
           "V_N'(x) <= gamma l(x, 0) (gamma = {:.6g}, allowance {:g} relative) at {} random points of "
           "B_eps (eps = {:.6g}) for N' = {}: largest ratio {:.6g} at N' = {}, x = {}{}; {} of {} "
           "evaluations failed; margin = (gamma - largest) / gamma",
           gamma, kAllowance, points.cols(), eps, horizons, worst->max_ratio, worst->horizon,
           point_text(points, worst->at),
           bounded ? ""
                   : " -- gamma does not bound the value functions "
                     "the horizon formula needs",
           failures, solves)});
}

}  // namespace tcbench
