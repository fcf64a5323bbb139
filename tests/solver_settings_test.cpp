// The declaration of the SolverSettings fields (tcbench/ocp/solver_setting_fields.hpp): every field
// reaches the worker message, the scenario ids and the docs as declared.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <type_traits>
#include <variant>

#include "suite/canonical.hpp"
#include "sweep/worker_protocol.hpp"
#include "tcbench/ocp/solver_setting_fields.hpp"

namespace tcbench {
namespace {

// `s` with field `f` away from its default (and still valid for the Ipopt back end).
SolverSettings with_other_value(const SolverSettingField& f, SolverSettings s) {
  std::visit(
      [&](auto member) {
        auto& value = s.*member;
        using T = std::remove_cvref_t<decltype(value)>;
        if constexpr (std::is_same_v<T, OcpBackend>) {
          value = OcpBackend::kRiccati;
        } else if constexpr (std::is_same_v<T, double>) {
          value *= 3.0;
        } else if constexpr (std::is_same_v<T, int>) {
          value += 2;
        } else if constexpr (std::is_same_v<T, bool>) {
          value = !value;
        } else if constexpr (std::is_same_v<T, std::string>) {
          value = f.choices.back();
        } else {
          value["max_soc"] = "2";
        }
      },
      f.member);
  return s;
}

bool same_field(const SolverSettingField& f, const SolverSettings& a, const SolverSettings& b) {
  return std::visit([&](auto member) { return a.*member == b.*member; }, f.member);
}

TEST(SolverSettingFields, EveryFieldRoundTripsThroughTheWorkerMessage) {
  for (const SolverSettingField& f : solver_setting_fields().fields) {
    Scenario scenario;
    scenario.solver = with_other_value(f, SolverSettings{});
    ASSERT_FALSE(holds_default(f, scenario.solver)) << f.key;
    const Scenario back = detail::scenario_from_json(detail::scenario_json(scenario));
    for (const SolverSettingField& g : solver_setting_fields().fields) {
      EXPECT_TRUE(same_field(g, back.solver, scenario.solver))
          << f.key << " changed, " << g.key << " differs";
    }
  }
}

TEST(SolverSettingFields, EveryFieldThatCanChangeAResultEntersTheIds) {
  const std::string defaults = detail::canonical_solver(SolverSettings{});
  for (const SolverSettingField& f : solver_setting_fields().fields) {
    const std::string changed = detail::canonical_solver(with_other_value(f, SolverSettings{}));
    if (f.in_id == InScenarioId::kNever) {
      EXPECT_EQ(changed, defaults) << f.key;
      EXPECT_THAT(defaults, testing::Not(testing::HasSubstr("solver." + f.key))) << f.key;
    } else {
      EXPECT_NE(changed, defaults) << f.key;
      EXPECT_THAT(changed, testing::HasSubstr("solver." + f.key)) << f.key;
    }
    if (f.in_id == InScenarioId::kUnlessDefault) {
      EXPECT_THAT(defaults, testing::Not(testing::HasSubstr("solver." + f.key + "="))) << f.key;
    }
  }
}

// The ids of every suite hash this text: it must not change (docs/suite-format.md, "Scenario ids").
TEST(SolverSettingFields, TheCanonicalFormOfTheDefaultsIsUnchanged) {
  EXPECT_EQ(
      detail::canonical_solver(SolverSettings{}),
      "solver.tol=1e-08\nsolver.acceptable_tol=1e-06\nsolver.max_iter=500\nsolver.max_cpu_time=1000000\n"
      "solver.mu_strategy=monotone\nsolver.warm_start_mu_init=1e-06\nsolver.warm_start_bound_push=1e-06\n"
      "solver.reuse_structure=1\nsolver.min_refinement_steps=0\nsolver.mumps_scaling=0\n");
}

TEST(SolverSettingFields, EveryCheckedFieldIsInTheCheckOrderOnce) {
  const SolverSettingFields& d = solver_setting_fields();
  for (std::size_t i = 0; i < d.fields.size(); ++i) {
    const auto n = std::count(d.check_order.begin(), d.check_order.end(), i);
    EXPECT_EQ(n, d.fields[i].check ? 1 : 0) << d.fields[i].key;
  }
}

TEST(SolverSettingFields, AFieldTheBackEndDoesNotUseMustKeepItsDefault) {
  for (const SolverSettingField& f : solver_setting_fields().fields) {
    if (f.back_ends.uses(OcpBackend::kRiccati)) continue;
    SolverSettings s = with_other_value(f, SolverSettings{});
    s.backend = OcpBackend::kRiccati;
    const auto message = s.validate();
    ASSERT_TRUE(message.has_value()) << f.key;
    EXPECT_EQ(*message, f.key + " (" + f.unused_as +
                            ") has no effect with backend 'riccati' (remove it, or use backend 'ipopt')");
  }
}

TEST(SolverSettingFields, TheDocsShowTheDeclaration) {
  std::ifstream in(std::string(TCBENCH_SOURCE_DIR) + "/docs/suite-format.md");
  ASSERT_TRUE(in) << "docs/suite-format.md is missing";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), testing::HasSubstr(solver_settings_doc_table()))
      << "docs/suite-format.md's [solver.NAME] table must be:\n"
      << solver_settings_doc_table();
}

}  // namespace
}  // namespace tcbench
