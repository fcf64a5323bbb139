#pragma once
/// \file terminal/certificate.hpp
/// What a trained strategy certifies: its named constants (c_e, c_delta, gamma, epsilon, C, rho, ...),
/// each with how it was obtained, the theoretical minimal stabilising horizon they imply, and
/// self-checks evaluated on samples.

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
