// Registering a user's systems and strategies: every mistake (an empty, malformed or taken name, a
// parameter or option table that is not one) is a tcbench::Error at registration that says what is
// wrong and registers nothing; a correct registration is known by name everywhere. tcbench::main with
// a failing setup prints that one line and exits 2 before any verb runs.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "tcbench/cli/main.hpp"
#include "tcbench/error.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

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
  EXPECT_EQ(err, "tcbench: register_strategy: 'lqr' is already registered\n");
  EXPECT_EQ(out, "");  // `list` did not run
}

}  // namespace
}  // namespace tcbench
