// SolverSettings::validate (tcbench/ocp/solver_settings.hpp), for every back end, from the declaration
// of the fields (tcbench/ocp/solver_setting_fields.hpp).
#include "tcbench/ocp/solver_settings.hpp"

#include <fmt/format.h>

#include "tcbench/ocp/solver_setting_fields.hpp"

namespace tcbench {
namespace {

// A back end would ignore a field it does not use silently, so it must keep its default there.
std::string unused_complaint(const SolverSettingField& f, OcpBackend backend) {
  std::string_view user;
  for (std::size_t i = 0; i < kOcpBackendNames.names.size() && user.empty(); ++i) {
    if (f.back_ends.uses(static_cast<OcpBackend>(i))) user = kOcpBackendNames.names[i];
  }
  return fmt::format("{} ({}) has no effect with backend '{}' (remove it, or use backend '{}')", f.key,
                     f.unused_as, to_string(backend), user);
}

}  // namespace

bool holds_default(const SolverSettingField& field, const SolverSettings& settings) {
  static const SolverSettings defaults;
  return std::visit([&](auto member) { return settings.*member == defaults.*member; }, field.member);
}

std::optional<SettingComplaint> first_invalid_setting(const SolverSettings& settings) {
  const SolverSettingFields& declaration = solver_setting_fields();
  for (const std::size_t i : declaration.check_order) {
    const SolverSettingField& f = declaration.fields[i];
    if (!f.check) continue;
    if (Complaint c = f.check(settings, f.key)) return SettingComplaint{&f, std::move(*c)};
  }
  for (const SolverSettingField& f : declaration.fields) {
    if (!f.back_ends.uses(settings.backend)) {
      if (!holds_default(f, settings)) return SettingComplaint{&f, unused_complaint(f, settings.backend)};
    } else if (f.backend_check) {
      if (Complaint c = f.backend_check(settings, f.key, settings.backend))
        return SettingComplaint{&f, std::move(*c)};
    }
  }
  return std::nullopt;
}

std::optional<std::string> SolverSettings::validate() const {
  if (auto complaint = first_invalid_setting(*this)) return std::move(complaint->message);
  return std::nullopt;
}

}  // namespace tcbench
