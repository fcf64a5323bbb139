// The OCP variable layout both back ends share (lib/src/ocp/ocp_layout.hpp, private to the library;
// tests reach it through tcbench_internal's include directories) and shift_warm_start, against
// indices and shifted points written out by hand for nx = 2, nu = 1, N = 3.
#include <gtest/gtest.h>

#include <cmath>

#include "ocp/ocp_layout.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/system.hpp"

namespace tcbench {
namespace {

// x_next = (x_0 + u, x_1 + 2u), or NaN everywhere when `diverges`; only step() is ever called.
class ToySystem final : public System {
 public:
  explicit ToySystem(bool diverges = false)
      : System("toy", 2, 1, make_box({-1.0, -INFINITY}, {1.0, 2.0}), make_box({-0.5}, {0.5}), {}),
        diverges_(diverges) {}
  void step(const VectorView& x, const VectorView& u, VectorOut x_next) const override {
    x_next << x(0) + u(0), x(1) + 2.0 * u(0);
    if (diverges_) x_next.setConstant(NAN);
  }
  void linearize(const VectorView&, const VectorView&, VectorOut, MatrixOut, MatrixOut) const override {}
  void lambda_hessian(const VectorView&, const VectorView&, const VectorView&, MatrixOut) const override {}

 private:
  static Box make_box(std::initializer_list<double> lower, std::initializer_list<double> upper) {
    Box b;
    b.lower = Eigen::Map<const Vector>(lower.begin(), static_cast<Eigen::Index>(lower.size()));
    b.upper = Eigen::Map<const Vector>(upper.begin(), static_cast<Eigen::Index>(upper.size()));
    return b;
  }
  bool diverges_;
};

Vector values(std::initializer_list<double> v) {
  return Eigen::Map<const Vector>(v.begin(), static_cast<Eigen::Index>(v.size()));
}

const detail::OcpLayout kLayout{2, 1, 3};  // z = [u_0, x_1 (2), u_1, x_2 (2), u_2, x_3 (2)]

TEST(OcpLayout, IndicesAreTheBlocksUkXk1InOrder) {
  EXPECT_EQ(kLayout.nb(), 3);
  EXPECT_EQ(kLayout.num_variables(), 9);
  EXPECT_EQ(kLayout.num_constraints(), 6);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(kLayout.u_index(k), 3 * k);
    EXPECT_EQ(kLayout.x_index(k + 1), 3 * k + 1);
    EXPECT_EQ(kLayout.g_index(k), 2 * k);
  }
}

TEST(OcpLayout, UnpackReadsEveryBlockBackIntoTrajectories) {
  OcpSolution out;
  out.iterate.z = Vector::LinSpaced(9, 0.0, 8.0);
  const Vector x0 = values({-1.0, -2.0});
  detail::unpack_trajectories(kLayout, x0, out);
  ASSERT_EQ(out.x.cols(), 4);
  ASSERT_EQ(out.u.cols(), 3);
  EXPECT_EQ(Vector(out.x.col(0)), x0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out.u(0, k), 3.0 * k);
    EXPECT_EQ(Vector(out.x.col(k + 1)), values({3.0 * k + 1, 3.0 * k + 2}));
  }
}

TEST(OcpLayout, ColdStartHoldsX0WithZeroInputsAndMultipliers) {
  PrimalDual it;
  const Vector x0 = values({0.25, -0.75});
  detail::cold_start(kLayout, x0, it);
  EXPECT_TRUE(detail::has_layout_shape(kLayout, it));
  EXPECT_EQ(it.z, values({0.0, 0.25, -0.75, 0.0, 0.25, -0.75, 0.0, 0.25, -0.75}));
  EXPECT_TRUE(it.z_lower.isZero(0.0) && it.z_upper.isZero(0.0) && it.lambda.isZero(0.0));
  it.lambda.resize(4);
  EXPECT_FALSE(detail::has_layout_shape(kLayout, it));
}

TEST(OcpLayout, BoxesBoundEveryInputAndStateButTheTerminalOne) {
  Vector lower(9), upper(9);
  detail::box_bounds(kLayout, ToySystem(), lower, upper);
  EXPECT_EQ(lower, values({-0.5, -1.0, -INFINITY, -0.5, -1.0, -INFINITY, -0.5, -INFINITY, -INFINITY}));
  EXPECT_EQ(upper, values({0.5, 1.0, 2.0, 0.5, 1.0, 2.0, 0.5, INFINITY, INFINITY}));
}

OcpSolution numbered_solution() {
  OcpSolution s;
  s.horizon = 3;
  s.iterate.z = Vector::LinSpaced(9, 0.0, 8.0);
  s.iterate.z_lower = Vector::LinSpaced(9, 10.0, 18.0);
  s.iterate.z_upper = Vector::LinSpaced(9, 20.0, 28.0);
  s.iterate.lambda = Vector::LinSpaced(6, 30.0, 35.0);
  return s;
}

TEST(ShiftWarmStart, MovesEveryBlockForwardAndPredictsTheTerminalState) {
  const PrimalDual w = shift_warm_start(numbered_solution(), ToySystem());
  // Blocks (u_1, x_2), (u_2, x_3), then (u_2, f(x_3, u_2)) = (6, (7 + 6, 8 + 12)).
  EXPECT_EQ(w.z, values({3, 4, 5, 6, 7, 8, 6, 13, 20}));
  EXPECT_EQ(w.z_lower, values({13, 14, 15, 16, 17, 18, 16, 17, 18}));
  EXPECT_EQ(w.z_upper, values({23, 24, 25, 26, 27, 28, 26, 27, 28}));
  EXPECT_EQ(w.lambda, values({32, 33, 34, 35, 34, 35}));
}

TEST(ShiftWarmStart, KeepsTheLastStateWhenThePredictionIsNotFinite) {
  const PrimalDual w = shift_warm_start(numbered_solution(), ToySystem(/*diverges=*/true));
  EXPECT_EQ(w.z, values({3, 4, 5, 6, 7, 8, 6, 7, 8}));
}

TEST(ShiftWarmStart, AnIterateOfAnotherShapeGivesAnEmptyWarmStart) {
  OcpSolution s = numbered_solution();
  s.iterate = PrimalDual{};  // a solve that stopped before its first iterate
  const PrimalDual w = shift_warm_start(s, ToySystem());
  EXPECT_EQ(w.z.size(), 0);
  EXPECT_EQ(w.lambda.size(), 0);
}

}  // namespace
}  // namespace tcbench
