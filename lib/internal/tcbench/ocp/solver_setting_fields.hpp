#pragma once
/// \file ocp/solver_setting_fields.hpp
/// Every SolverSettings field declared once, as terminal/option_table.hpp declares a strategy's
/// options: its key, the member it is stored in (whose type is the field's type), what it means, the
/// back ends that use it, its check and how it enters scenario ids. The suite's [solver.NAME] keys
/// and their parsing, SolverSettings::validate, the canonical text of scenario ids, the worker
/// messages and the table of docs/suite-format.md (solver_settings_doc_table) all come from it, so
/// a new field is one entry here and one member of SolverSettings.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tcbench/ocp/ocp_backend.hpp"
#include "tcbench/ocp/solver_settings.hpp"
#include "tcbench/value_check.hpp"

namespace tcbench {

/// The back ends that use a field, one bit per OcpBackend value.
struct SettingBackEnds {
  std::uint32_t bits = 0;
  [[nodiscard]] constexpr bool uses(OcpBackend backend) const {
    return ((bits >> static_cast<unsigned>(backend)) & 1U) != 0;
  }
};
inline constexpr SettingBackEnds kEveryBackEnd{0b11};
inline constexpr SettingBackEnds kIpoptOnly{1U << static_cast<unsigned>(OcpBackend::kIpopt)};

/// How a field enters the canonical text of scenario ids ("solver.KEY=VALUE").
enum class InScenarioId {
  kAlways,
  /// Only away from its default, so that the ids of suites written before the field existed stay.
  kUnlessDefault,
  kNever,  ///< it cannot change a result (print_level)
};

/// The member a field is stored in; its type is the field's type (the option map: a table of
/// further options by name, their values as text).
using OptionMap = std::map<std::string, std::string>;
using SettingMember =
    std::variant<OcpBackend SolverSettings::*, double SolverSettings::*, int SolverSettings::*,
                 bool SolverSettings::*, std::string SolverSettings::*, OptionMap SolverSettings::*>;

/// The whole message about field KEY of the settings ("KEY must be ..."), nullopt when it is valid.
using SettingCheck = std::function<Complaint(const SolverSettings& settings, std::string_view key)>;
/// What is wrong with one entry of an option map (ipopt_option_problem), nullopt when nothing is.
using EntryCheck = std::function<Complaint(const std::string& name, const std::string& value)>;
/// What a back end that uses the field additionally asks of it, nullopt when the value will do.
using BackEndCheck =
    std::function<Complaint(const SolverSettings& settings, std::string_view key, OcpBackend backend)>;

struct SolverSettingField {
  std::string key;  ///< the [solver.NAME] key, "solver.KEY" in ids, the key in worker messages
  SettingMember member;
  std::string meaning;     ///< the docs' meaning column
  std::string constraint;  ///< the docs' constraint column (what `check` enforces, in words)
  SettingBackEnds back_ends = kEveryBackEnd;
  /// What the field is to a back end that does not use it ("a MUMPS setting"), for the complaint
  /// that it has no effect there.
  std::string unused_as;
  InScenarioId in_id = InScenarioId::kAlways;
  std::vector<std::string> choices;  ///< the values a string field takes (empty: any text)
  SettingCheck check;                ///< empty: every value is valid
  EntryCheck entry_check;            ///< an option map's check of each entry
  BackEndCheck backend_check;        ///< empty: every valid value will do for every back end using it
};

/// The fields in declaration order (the order of the docs' table, of suite keys and of ids) and the
/// order in which validate() checks them, which decides which complaint settings with several bad
/// fields get.
struct SolverSettingFields {
  std::vector<SolverSettingField> fields;
  std::vector<std::size_t> check_order;  ///< indices into `fields`
};

/// The declaration (built once).
const SolverSettingFields& solver_setting_fields();

/// The first invalid field of `settings` and what is wrong with it ("KEY must be ..."): first the
/// fields' checks in check order, then, in declaration order, what the chosen back end asks of the
/// fields it uses and that the fields it does not use keep their defaults.
struct SettingComplaint {
  const SolverSettingField* field;
  std::string message;
};
std::optional<SettingComplaint> first_invalid_setting(const SolverSettings& settings);

/// Whether `settings` holds the field's default (that of a default SolverSettings).
[[nodiscard]] bool holds_default(const SolverSettingField& field, const SolverSettings& settings);

/// The markdown table of docs/suite-format.md's [solver.NAME] section, one row per field, each line
/// ending in '\n'; a test checks that the document contains it.
std::string solver_settings_doc_table();

}  // namespace tcbench
