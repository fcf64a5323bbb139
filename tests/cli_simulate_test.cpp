// End-to-end: the tcbench binary's simulate and list verbs, and their input errors (exit status 2).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace tcbench {
namespace {

using test::run_command;
using test::tcbench_binary;

TEST(CliSimulate, OrbitalLqrN40MatchesInfiniteHorizonCost) {
  const auto r = run_command(
      tcbench_binary() +
      " simulate --system orbital --terminal lqr --horizon 40 --x0 0.4,-0.4,0,0 --steps 150 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_NEAR(j["cost_ratio"].get<double>(), 1.0, 1e-4);
  for (const char* key : {"system", "terminal", "horizon", "steps", "x0", "closed_loop_cost", "v_inf",
                          "cost_ratio", "converged", "first_converged_step", "final_state_norm",
                          "max_constraint_violation", "solver_failures", "solve_time_median_s",
                          "solve_time_p95_s", "solve_cpu_median_s", "ipopt_iterations_median"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["x0"].size(), 4u);
  EXPECT_EQ(j["solver_failures"].get<int>(), 0);
  EXPECT_LE(j["max_constraint_violation"].get<double>(), 1e-6);
}

TEST(CliSimulate, TextSummaryMentionsTheCostRatio) {
  const auto r =
      run_command(tcbench_binary() +
                  " simulate --system double-integrator --terminal none --horizon 5 --x0 1,0 --steps 30");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("cost ratio"), std::string::npos);
}

struct BadInput {
  std::string args;
  std::string expected_fragment;
};

class CliSimulateErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliSimulateErrors, ExitWithStatusTwoAndOneLineNamingTheProblem) {
  const auto r = run_command(tcbench_binary() + " simulate " + GetParam().args, /*merge_stderr=*/true);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(GetParam().expected_fragment), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "expected exactly one line: " << r.out;
  EXPECT_EQ(r.out.rfind("tcbench: ", 0), 0u) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, CliSimulateErrors,
    ::testing::Values(
        BadInput{"--system nope --terminal lqr --horizon 10 --x0 0,0,0,0",
                 "unknown system 'nope' (valid: orbital"},
        BadInput{"--system orbital --terminal nope --horizon 10 --x0 0,0,0,0",
                 "unknown terminal strategy 'nope' (did you mean 'none'?)"},
        BadInput{"--system orbital --terminal pontryagin --horizon 10 --x0 0,0,0,0",
                 "unknown terminal strategy 'pontryagin' (valid: none"},
        BadInput{"--system orbital --terminal lqr --horizon 10 --x0 0.1,0.2",
                 "--x0 has 2 entries, system 'orbital' has 4"},
        BadInput{"--system orbital --terminal lqr --horizon 10 --x0 0.9,0,0,0", "outside the state box"},
        BadInput{"--system orbital --terminal lqr --horizon 0 --x0 0,0,0,0", "--horizon must be >= 1"},
        BadInput{"--system orbital --terminal lqr --horizon -3 --x0 0,0,0,0", "--horizon must be >= 1"},
        BadInput{"--system orbital --terminal lqr --horizon 10 --x0 0,a,0,0", "--x0: 'a' is not a number"},
        BadInput{"--system orbital --terminal lqr --horizon 10 --x0 0,nan,0,0",
                 "--x0: entries must be finite"},
        BadInput{"--system orbital --terminal lqr --horizon 10 --x0 0,0,0,0 --steps 0",
                 "--steps must be >= 1"},
        BadInput{"--system orbital --terminal lqr --x0 0,0,0,0", "--horizon"}));

TEST(CliList, NamesEverySystemAndStrategy) {
  const auto r = run_command(tcbench_binary() + " list");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* name : {"orbital", "chen-allgower", "nevistic-primbs", "quadruple-tank", "linear-scalar",
                           "double-integrator", "linear-orbital", "none", "lqr"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST(Cli, UnknownVerbIsAUsageError) {
  EXPECT_EQ(run_command(tcbench_binary() + " frobnicate").exit_code, 2);
  EXPECT_EQ(run_command(tcbench_binary()).exit_code, 2);
}

}  // namespace
}  // namespace tcbench
