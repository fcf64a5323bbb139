#include "tcbench/systems/linear.hpp"

#include <fmt/format.h>

#include "systems/models.hpp"
#include "systems/orbital_parameters.hpp"
#include "tcbench/error.hpp"

namespace tcbench {
namespace {

class LinearSystem final : public System {
 public:
  LinearSystem(std::string name, Matrix A, Matrix B, Box state_box, Box input_box)
      : System(std::move(name), static_cast<int>(A.rows()), static_cast<int>(B.cols()), std::move(state_box),
               std::move(input_box), {}),
        A_(std::move(A)),
        B_(std::move(B)) {}

  void step(const VectorView& x, const VectorView& u, VectorOut x_next) const override {
    x_next.noalias() = A_ * x;
    x_next.noalias() += B_ * u;
  }
  void linearize(const VectorView& x, const VectorView& u, VectorOut x_next, MatrixOut A,
                 MatrixOut B) const override {
    step(x, u, x_next);
    A = A_;
    B = B_;
  }
  void lambda_hessian(const VectorView&, const VectorView&, const VectorView&, MatrixOut H) const override {
    H.setZero();
  }

 private:
  Matrix A_;
  Matrix B_;
};

}  // namespace

std::shared_ptr<const System> make_linear_system(std::string name, Matrix A, Matrix B, Box state_box,
                                                 Box input_box) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || state_box.dim() != n || input_box.dim() != B.cols() ||
      state_box.upper.size() != n || input_box.upper.size() != B.cols()) {
    throw Error(fmt::format("linear system '{}': inconsistent dimensions (A {}x{}, B {}x{}, X {}, U {})",
                            name, A.rows(), A.cols(), B.rows(), B.cols(), state_box.dim(), input_box.dim()));
  }
  return std::make_shared<LinearSystem>(std::move(name), std::move(A), std::move(B), std::move(state_box),
                                        std::move(input_box));
}

namespace detail {

Problem make_linear_scalar(const ResolvedParameters& p) {
  Matrix A(1, 1), B(1, 1);
  A << p.at("a");
  B << 1.0;
  const double bound = p.at("bound");
  return Problem{make_linear_system("linear-scalar", A, B, Box::uniform(1, -bound, bound),
                                    Box::uniform(1, -bound, bound)),
                 StageCost(Matrix::Identity(1, 1), Matrix::Identity(1, 1))};
}

Problem make_double_integrator(const ResolvedParameters& p) {
  Matrix A(2, 2), B(2, 1);
  A << 1.0, 1.0, 0.0, 1.0;
  B << 0.5, 1.0;
  const double bound = p.at("bound");
  return Problem{make_linear_system("double-integrator", A, B, Box::uniform(2, -bound, bound),
                                    Box::uniform(1, -bound, bound)),
                 StageCost(Matrix::Identity(2, 2), Matrix::Identity(1, 1))};
}

Problem make_linear_orbital(const ResolvedParameters& resolved) {
  // Clohessy-Wiltshire linearisation of the orbital model (theory §1), Euler-discretised.
  const OrbitalParameters p = orbital_parameters(resolved);
  Matrix Ac(4, 4);
  Ac << 0, 0, 1, 0, 0, 0, 0, 1, 3, 0, 0, 2, 0, 0, -2, 0;
  Matrix Bc = Matrix::Zero(4, 2);
  Bc(2, 0) = 1.0;
  Bc(3, 1) = 1.0;
  return Problem{make_linear_system("linear-orbital", Matrix::Identity(4, 4) + p.dt * Ac, p.dt * Bc,
                                    Box::uniform(4, -p.x_max, p.x_max), Box::uniform(2, -p.u_max, p.u_max)),
                 StageCost(p.q * Matrix::Identity(4, 4), p.r * Matrix::Identity(2, 2))};
}

}  // namespace detail
}  // namespace tcbench
