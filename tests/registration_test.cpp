// Registering a user's systems and strategies: every mistake (an empty, malformed or taken name, a
// parameter or option table that is not one) is a tcbench::Error at registration that says what is
// wrong and registers nothing; a correct registration is known by name everywhere. tcbench::main with
// a failing setup prints that one line (named as argv[0] names the program) and exits 2 before any verb
// runs. A declared version enters the scenario ids; what a sweep's workers know is compared with it.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "sweep/worker_handshake.hpp"
#include "tcbench/cli/main.hpp"
#include "tcbench/error.hpp"
#include "tcbench/program.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/version.hpp"

namespace tcbench {
namespace {

// A factory for registrations that must fail before it is ever called.
Problem never_built(const ResolvedParameters&) { throw Error("the factory was called"); }

class NullStrategy final : public Strategy {
 public:
  [[nodiscard]] std::string name() const override { return "null"; }
  [[nodiscard]] TrainedTerminal train(const Problem&) const override { return {}; }
};

// A factory that accepts every option value.
StrategyFactory accepting() {
  return [](const StrategyOptions&) -> std::unique_ptr<Strategy> { return std::make_unique<NullStrategy>(); };
}

// The message register_system throws for `info`, or "" when it registered.
std::string system_error(const SystemInfo& info, SystemFactory make = never_built) {
  try {
    register_system(info, std::move(make));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string strategy_error(const StrategyInfo& info, StrategyFactory make = accepting(),
                           TerminalCostCodec codec = {}) {
  try {
    register_strategy(info, std::move(make), std::move(codec));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RegisterSystem, RefusesBadNamesAndParameterTablesAndRegistersNothing) {
  const std::size_t before = system_catalog().size();
  EXPECT_EQ(system_error({"", "d", {}}),
            "register_system: the name '' must be non-empty and of [A-Za-z0-9_.-]");
  EXPECT_EQ(system_error({"my system", "d", {}}),
            "register_system: the name 'my system' must be non-empty and of [A-Za-z0-9_.-]");
  EXPECT_EQ(system_error({"orbital", "d", {}}), "register_system: 'orbital' is already registered");
  EXPECT_EQ(system_error({"s", "d", {{"", 1.0, "m"}}}),
            "register_system: system 's' has a parameter without a name");
  EXPECT_EQ(system_error({"s", "d", {{"a", 1.0, "m"}, {"a", 2.0, "m"}}}),
            "register_system: system 's' lists parameter 'a' twice");
  EXPECT_EQ(system_error({"s", "d", {{"a", 0.0, "m", ParameterKind::kPositive}}}),
            "register_system: system 's': the default of parameter 'a' must be positive, got 0");
  EXPECT_EQ(system_error({"s", "d", {{"a", 1.5, "m", ParameterKind::kPositiveInteger}}}),
            "register_system: system 's': the default of parameter 'a' must be a positive integer, got 1.5");
  EXPECT_EQ(system_error({"s", "d", {}}, nullptr), "register_system: system 's' has no factory");
  EXPECT_EQ(system_error({"s", "d", {}, "1 0"}),
            "register_system: system 's': the version '1 0' must be of [A-Za-z0-9_.+-]");
  EXPECT_EQ(system_catalog().size(), before);
  EXPECT_FALSE(find_system("s").has_value());
}

TEST(RegisterSystem, ARegisteredSystemIsBuiltByNameWithItsParametersChecked) {
  ASSERT_EQ(system_error({"test-registered", "d", {{"n", 2, "m", ParameterKind::kPositiveInteger}}},
                         [](const ResolvedParameters&) { return make_problem("double-integrator"); }),
            "");
  EXPECT_EQ(system_catalog().back().name, "test-registered");
  EXPECT_EQ(resolve_parameters("test-registered").at("n"), 2.0);
  EXPECT_EQ(make_problem("test-registered").nx(), 2);
  EXPECT_THROW(
      {
        try {
          (void)make_problem("test-registered", {{"n", 0.5}});
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(),
                       "system 'test-registered': parameter 'n' must be a positive integer, got 0.5");
          throw;
        }
      },
      Error);
  EXPECT_EQ(system_error({"test-registered", "again", {}}),
            "register_system: 'test-registered' is already registered");
}

TEST(RegisterStrategy, RefusesBadNamesAndOptionTablesAndRegistersNothing) {
  const std::size_t before = strategy_catalog().size();
  EXPECT_EQ(strategy_error({"", "d", {}}),
            "register_strategy: the name '' must be non-empty and of [A-Za-z0-9_.-]");
  EXPECT_EQ(strategy_error({"lqr", "d", {}}), "register_strategy: 'lqr' is already registered");
  EXPECT_EQ(strategy_error({"t", "d", {{"", "1", "m"}}}),
            "register_strategy: strategy 't' has an option without a name");
  EXPECT_EQ(strategy_error({"t", "d", {{"k", "1", "m"}, {"k", "2", "m"}}}),
            "register_strategy: strategy 't' lists option 'k' twice");
  const StrategyFactory refusing = [](const StrategyOptions&) -> std::unique_ptr<Strategy> {
    throw Error("option 'k' must be positive, got -1");
  };
  EXPECT_EQ(strategy_error({"t", "d", {{"k", "-1", "m"}}}, refusing),
            "register_strategy: strategy 't' refuses its own defaults: option 'k' must be positive, got -1");
  EXPECT_EQ(strategy_error({"t", "d", {}}, nullptr), "register_strategy: strategy 't' has no factory");
  EXPECT_EQ(strategy_error({"t", "d", {}, "v\n2"}),
            "register_strategy: strategy 't': the version 'v\n2' must be of [A-Za-z0-9_.+-]");
  TerminalCostCodec half;
  half.save = [](const TerminalCost&) { return nlohmann::json::object(); };
  EXPECT_EQ(strategy_error({"t", "d", {}}, accepting(), half),
            "register_strategy: strategy 't': a cost codec needs both save and restore");
  EXPECT_EQ(strategy_catalog().size(), before);
  EXPECT_THROW((void)make_strategy("t"), Error);
}

TEST(RegisterStrategy, ARegisteredStrategyIsMadeByNameWithItsDeclaredKeysOnly) {
  ASSERT_EQ(strategy_error({"test-registered", "d", {{"k", "1", "m"}}}), "");
  EXPECT_EQ(strategy_catalog().back().name, "test-registered");
  EXPECT_EQ(make_strategy("test-registered", {{"k", "3"}})->name(), "null");
  EXPECT_EQ(resolve_strategy_options("test-registered"), (StrategyOptions{{"k", "1"}}));
  EXPECT_FALSE(static_cast<bool>(cost_codec("test-registered")));
  EXPECT_THROW((void)make_strategy("test-registered", {{"q", "3"}}), Error);  // undeclared key
}

// A declared version enters the canonical text of every scenario on that system or with that strategy,
// and so its id; an entry that declares none (every built-in) adds nothing, so its ids stay.
TEST(Versions, ADeclaredVersionEntersTheScenarioIdsAndNoneAddsNothing) {
  ASSERT_EQ(system_error({"test-versioned", "d", {}, "1.2"},
                         [](const ResolvedParameters&) { return make_problem("double-integrator"); }),
            "");
  ASSERT_EQ(strategy_error({"test-versioned", "d", {}, "3.0+rc1"}), "");
  EXPECT_EQ(system_version("test-versioned"), "1.2");
  EXPECT_EQ(strategy_version("test-versioned"), "3.0+rc1");
  Scenario s;
  s.system_name = "test-versioned";
  s.terminal_name = "test-versioned";
  s.x0 = Vector::Zero(2);
  const std::string text = scenario_canonical_text(s);
  EXPECT_NE(text.find("\nsystem.name=test-versioned\nsystem.version=1.2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nterminal.name=test-versioned\nterminal.version=3.0+rc1\n"), std::string::npos)
      << text;
  Scenario built_in = s;
  built_in.system_name = "double-integrator";
  built_in.terminal_name = "lqr";
  EXPECT_EQ(system_version("double-integrator"), "");
  EXPECT_EQ(scenario_canonical_text(built_in).find(".version="), std::string::npos);
}

// What a worker says it knows is compared entry by entry: the one line names what it lacks and what
// it declares differently; what only the worker has does no harm.
TEST(WorkerHandshake, TheMismatchLineNamesWhatTheWorkersLackOrDeclareDifferently) {
  const nlohmann::json mine = detail::registrations_json();
  EXPECT_EQ(detail::registrations_mismatch(mine, mine), "");
  nlohmann::json theirs = mine;
  theirs["systems"]["only-in-the-worker"] = "0";
  EXPECT_EQ(detail::registrations_mismatch(mine, theirs), "");
  theirs["systems"].erase("orbital");
  theirs["strategies"].erase("avi");
  theirs["strategies"].erase("lqr");
  const std::string how =
      ": register every system and strategy in the setup function of TCBENCH_MAIN(setup), which runs for "
      "every verb and in the worker processes, not only for some verbs; nothing was run";
  EXPECT_EQ(
      detail::registrations_mismatch(mine, theirs),
      "the sweep's worker processes lack system 'orbital', strategy 'avi' and strategy 'lqr', which this "
      "program registered" +
          how);
  theirs["strategies"]["none"] = "0123456789abcdef";
  EXPECT_EQ(
      detail::registrations_mismatch(mine, theirs),
      "the sweep's worker processes lack system 'orbital', strategy 'avi' and strategy 'lqr' and declare "
      "strategy 'none' differently from this program (parameters, options or version)" +
          how);
  // A registration this process makes after the worker's hello is one the worker lacks.
  const nlohmann::json before = detail::registrations_json();
  ASSERT_EQ(strategy_error({"test-handshake", "d", {{"k", "1", "m"}}}), "");
  EXPECT_EQ(
      detail::registrations_mismatch(detail::registrations_json(), before),
      "the sweep's worker processes lack strategy 'test-handshake', which this program registered" + how);
}

TEST(Program, ADeclaredNameAndVersionAreCheckedAndReplaceTheStockOnes) {
  const ProgramInfo stock = program_info();
  EXPECT_EQ(stock, (ProgramInfo{"tcbench", std::string(kVersion)}));
  const auto error = [](ProgramInfo info) -> std::string {
    try {
      declare_program(std::move(info));
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({"my tcbench", "1"}),
            "declare_program: the name 'my tcbench' must be non-empty and of [A-Za-z0-9_.-]");
  EXPECT_EQ(error({"my-tcbench", ""}),
            "declare_program: program 'my-tcbench': the version '' must be non-empty and of [A-Za-z0-9_.+-]");
  EXPECT_EQ(program_info(), stock);  // nothing declared
  EXPECT_EQ(error({"my-tcbench", "1.2.0"}), "");
  EXPECT_EQ(program_info(), (ProgramInfo{"my-tcbench", "1.2.0"}));
  EXPECT_EQ(program_text(), "my-tcbench 1.2.0");
  declare_program(stock);
}

TEST(CliMain, ASetupThatThrowsPrintsOneLineAndExitsTwoBeforeAnyVerb) {
  std::vector<std::string> words{"my-tcbench", "list"};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int status = tcbench::main(2, argv.data(), [] {
    register_strategy({"lqr", "again", {}}, accepting());
  });
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 2);
  EXPECT_EQ(err,
            "my-tcbench: register_strategy: 'lqr' is already registered\n");  // named as argv[0] names it
  EXPECT_EQ(out, "");                                                         // `list` did not run
}

}  // namespace
}  // namespace tcbench
