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
///  * bound, bound_set: certificates.csv columns of the same names, the report's certificate table and
///    the key of its strategies table, which ranks theoretical horizons only within one (bound, set)
///    (docs/theory.md §8.1). Leave them empty where the horizon rests on nothing tcbench names; the
///    report then says "not stated".
///  * auto_options: certificates.csv `auto_options` ("omega = 0.171356; vbar = 50") and the report's
///    certificate table: every option that took its problem-derived default, with the value used.
///  * checks: certificates.csv `checks_passed` (all passed) and the report's certificate table; each
///    check's name, margin and detail are kept with the certificate (`tcbench train`, terminal files).
///  * audits: certificates.csv `horizon_audit` (horizon_audit()) and the report's "not backed" notes:
///    tcbench's own tests of what the horizon formula assumes but cannot see (today one, that gamma
///    bounds the value functions, docs/theory.md §8.3). They judge the theoretical horizon, not the
///    trained cost, so they stay out of checks_passed; kept like the checks.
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

/// An option whose default is derived from the problem ("auto", docs/theory.md §8.2), with the value
/// training used.
struct AutoOption {
  std::string name;
  double value = 0.0;
};

/// The bounds of tcbench's built-in certificates, as the `bound` of a certificate names them.
inline constexpr const char* kSeedTheorem5ReadingB = "seed Thm 5, reading B";
inline constexpr const char* kKohlerAllgowerTail = "Kohler-Allgower N_KA(M) (reconstructed)";
inline constexpr const char* kGruneAlphaN = "Grune sharp alpha_N";

/// How the detail of a check or audit that did not apply begins (and Certificate::horizon_audit()'s
/// verdict when none applied).
inline constexpr const char* kNotCheckedPrefix = "not checked";
/// Certificate::horizon_audit()'s other verdicts, as certificates.csv writes them.
inline constexpr const char* kHorizonAuditPassed = "passed";
inline constexpr const char* kHorizonAuditFailed = "failed";

struct Certificate {
  std::string strategy;
  std::vector<CertificateConstant> constants;
  /// Theoretical minimal stabilising horizon; empty where the theory gives none.
  std::optional<int> horizon;
  /// The formula or reading that produced `horizon`, e.g. "N_KA(M), theory §4.3".
  std::string horizon_source;
  /// The theorem and reading `horizon` rests on (kSeedTheorem5ReadingB, ...); empty: not stated.
  std::string bound;
  /// The set its constants were measured on: "Omega = [-0.12, 0.12]^4", "B_eps = {x'Qx <= 1.468}",
  /// "linearisation at the origin"; empty: not stated.
  std::string bound_set;
  std::vector<AutoOption> auto_options;
  std::vector<SelfCheck> checks;
  /// Audits of the horizon bound's hypotheses (add_common_checks). One that does not apply passes
  /// with a detail that starts with kNotCheckedPrefix.
  std::vector<SelfCheck> audits;

  void set(const std::string& name, double value, std::string how = {});
  [[nodiscard]] std::optional<double> get(const std::string& name) const;
  /// Every check passed (add_common_checks makes "the horizon bound applies" one of them).
  [[nodiscard]] bool checks_passed() const;
  /// The names of the failed checks, in order.
  [[nodiscard]] std::vector<std::string> failed_checks() const;
  /// The verdict on the theoretical horizon: empty without one; "failed" when an audit failed (the
  /// horizon is not backed); "not checked" when no audit applied; else "passed".
  [[nodiscard]] std::string horizon_audit() const;
  /// Records that option `name` took its automatic default `value` (replacing an earlier record).
  void set_auto(const std::string& name, double value);
  /// "omega = 0.171356; tail = 14" (shortest round-trip numbers), empty when no option was auto.
  [[nodiscard]] std::string auto_options_text() const;
};

/// "Omega = [-w, w]^n" for the box [-w, w]^n (w in shortest round-trip form).
std::string box_set_text(double half_width, int n);
/// "B_eps = {x'Qx <= eps}" (eps in shortest round-trip form).
std::string ball_set_text(double epsilon);

}  // namespace tcbench
