// A model that is not finite somewhere is named where it fails: the function (f, its derivatives, l,
// V_f), the point (x, u) and the component, 1-based as results.csv counts them (x1, x2, ... u1). A
// closed loop's message says it on both back ends, a suite with such an initial state is refused
// with file:line, and a minimal-horizon search that finds nothing says when its loops failed on the
// model instead of reading as a horizon beyond the range.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "tcbench/closed_loop.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/horizon_search.hpp"
#include "tcbench/systems/autodiff_system.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {
namespace {

using ::testing::HasSubstr;

// A stable 2-state plant whose dynamics are NaN in x1 for x1 > 1.9 (the value only: its derivatives
// stay finite, as in a model that returns NaN outside the range it was fitted on).
struct NanAboveDynamics {
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 2, 1>& out) const {
    const bool outside = x(0) > T(1.9);
    out(0) = T(0.9) * x(0) + T(0.1) * x(1) + (outside ? T(std::numeric_limits<double>::quiet_NaN()) : T(0.0));
    out(1) = T(0.8) * x(1) + T(0.1) * u(0);
  }
};

Problem make_nan_above(const ResolvedParameters&) {
  return {make_autodiff_system<2, 1>("test-nan-above", NanAboveDynamics{}, Box::uniform(2, -3.0, 3.0),
                                     Box::uniform(1, -2.0, 2.0)),
          StageCost(Matrix::Identity(2, 2), 0.1 * Matrix::Identity(1, 1))};
}

// Registered once for the process (the catalog is process-wide).
const Problem& nan_above() {
  static const Problem p = [] {
    register_system(
        {"test-nan-above", "2 states, f is NaN in x1 for x1 > 1.9 (a test of non_finite.hpp)", {}},
        make_nan_above);
    return make_problem("test-nan-above");
  }();
  return p;
}

Vector state(double x1, double x2) {
  Vector x(2);
  x << x1, x2;
  return x;
}

TEST(NonFiniteModel, NamesTheFunctionThePointAndTheComponent) {
  const Problem& p = nan_above();
  EXPECT_FALSE(first_non_finite_at(p, state(1.5, 0.0), Vector::Zero(1), Vector::Ones(2)));
  const auto bad = first_non_finite_at(p, state(1.95, 0.0), Vector::Zero(1), Vector::Ones(2));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->function, ModelFunction::kDynamics);
  EXPECT_EQ(bad->component, "x1");
  EXPECT_EQ(describe(*bad), "f(x, u) is nan in x1 at x = [1.95, 0], u = [0]");
  // V_f: its value, then its gradient and Hessian by component.
  Matrix P = Matrix::Identity(2, 2);
  P(1, 1) = std::numeric_limits<double>::infinity();
  const QuadraticTerminalCost terminal(P);
  const auto vf = first_non_finite_of_terminal(terminal, state(0.0, 1.0));
  ASSERT_TRUE(vf);
  EXPECT_EQ(describe(*vf), "V_f(x) is inf at x = [0, 1]");
  const auto grad =
      first_non_finite_of_terminal(terminal, state(0.0, 1.0), bit(ModelFunction::kTerminalGradient));
  ASSERT_TRUE(grad);
  EXPECT_EQ(describe(*grad), "the gradient of V_f is inf in x2 at x = [0, 1]");
  const auto hess =
      first_non_finite_of_terminal(terminal, state(0.0, 0.0), bit(ModelFunction::kTerminalHessian));
  ASSERT_TRUE(hess);
  EXPECT_EQ(hess->component, "(x2, x2)");
  EXPECT_TRUE(names_non_finite_model(std::string(kNonFiniteModelMarker) + describe(*hess)));
  EXPECT_FALSE(names_non_finite_model("first failed solve at step 0 (invalid_number_detected)"));
}

class NonFiniteLoop : public ::testing::TestWithParam<OcpBackend> {};

TEST_P(NonFiniteLoop, TheFailedSolveNamesFAtItsPointAndComponent) {
  const Problem& p = nan_above();
  SolverSettings settings;
  settings.backend = GetParam();
  const auto solver = make_ocp_solver(settings);
  const ZeroTerminalCost none;
  ClosedLoopSettings loop;
  loop.steps = 20;
  // From x1 = 1.95 the first evaluation of f, at the initial state, is NaN in x1.
  const ClosedLoopResult r = simulate_closed_loop(p, none, *solver, state(1.95, 0.0), 5, loop);
  EXPECT_FALSE(r.converged);
  ASSERT_TRUE(r.non_finite);
  EXPECT_EQ(r.non_finite->step, 0);
  EXPECT_EQ(r.non_finite->value.function, ModelFunction::kDynamics);
  EXPECT_EQ(r.non_finite->value.component, "x1");
  const std::string message = describe_outcome(r, loop);
  EXPECT_THAT(message, HasSubstr("non-finite model: f(x, u) is nan in x1 at x = [1.95, 0], u = ["));
  EXPECT_TRUE(names_non_finite_model(message));
  // From inside the model's range the loop converges and names nothing.
  const ClosedLoopResult ok = simulate_closed_loop(p, none, *solver, state(1.5, 0.0), 5, loop);
  EXPECT_FALSE(ok.non_finite);
}

INSTANTIATE_TEST_SUITE_P(Backends, NonFiniteLoop, ::testing::Values(OcpBackend::kIpopt, OcpBackend::kRiccati),
                         [](const auto& p) { return std::string(to_string(p.param)); });

std::string parse_error(std::string_view text) {
  try {
    (void)parse_suite_string(text, "t.toml");
  } catch (const SuiteError& e) {
    return e.what();
  }
  return "(parsed without error)";
}

TEST(NonFiniteModel, ASuiteWithANonFiniteInitialStateIsRefusedAtItsLine) {
  (void)nan_above();
  constexpr std::string_view kHead = R"([suite]
name = "t"
[[system]]
name = "test-nan-above"
)";
  constexpr std::string_view kTail = R"(
[[terminal]]
name = "none"
[horizons]
list = [5]
)";
  const auto suite = [&](std::string_view states) {
    return std::string(kHead) + std::string(states) + std::string(kTail);
  };
  EXPECT_EQ(parse_error(suite("initial_states = [[1.5, 0]]")), "(parsed without error)");
  EXPECT_EQ(
      parse_error(suite("initial_states = [[1.5, 0], [1.95, 0]]")),
      "t.toml:5:29: 'system[0].initial_states[1]': the model of system 'test-nan-above' is not finite at "
      "this initial state: f(x, u) is nan in x1 at x = [1.95, 0], u = [0] (u: the input nearest 0 in U)");
  // A grid names the generated state by its index, at the grid's table.
  EXPECT_THAT(
      parse_error(suite("initial_states = { grid = { lower = [1.5, 0], upper = [2, 0], points = [2, 1] } }")),
      HasSubstr("t.toml:5:18: 'system[0].initial_states' state 1: the model of system 'test-nan-above' is "
                "not finite at this initial state: f(x, u) is nan in x1 at x = [2, 0], u = [0]"));
}

TEST(NonFiniteModel, TheSearchSaysWhenItsLoopsFailedOnTheModel) {
  // Every loop from N = 4 on fails on the model: the search counts them as failing, as before, and
  // names the first, so that finding nothing reads as the model's fault, not only the range's.
  LoopOutcome broken;
  broken.non_finite_model = true;
  const SearchResult r = run_search({1, 60, 3}, {}, [&](int n) { return n >= 4 ? broken : LoopOutcome{}; });
  EXPECT_EQ(r.visited, (std::vector<int>{1, 2, 4, 8, 16, 32, 60}));
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.non_finite_at, 4);
  const SearchResult plain = run_search({1, 60, 3}, {}, [](int) { return LoopOutcome{}; });
  EXPECT_FALSE(plain.non_finite_at);
}

}  // namespace
}  // namespace tcbench
