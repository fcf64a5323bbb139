#pragma once
/// \file system.hpp
/// Discrete-time model x+ = f(x, u) with exact first and second derivatives and box constraints.
///
/// A System is immutable after construction and shared read-only across threads. All evaluation
/// methods write into caller-provided storage so that solver callbacks never allocate.
///
/// The contract of an implementation (a user's model as well; make_autodiff_system in
/// systems/autodiff_system.hpp fulfils all of it from the dynamics alone, docs/extending.md):
///  * step, linearize and lambda_hessian are const and may run on any number of threads at once on
///    the same object (a sweep shares one System between all its workers): no mutable state, no
///    caches without their own synchronisation.
///  * They run inside Ipopt's callbacks, once or more per iteration of every OCP solve: they must not
///    allocate on the heap and must not throw.
///    A value that is not finite is allowed (Ipopt cuts back such a step).
///  * linearize and lambda_hessian are exact derivatives of step (Ipopt uses them as the exact
///    Jacobian and Hessian); lambda_hessian is symmetric and includes the u-u and x-u blocks.
///  * name() is the name the system is registered under; nx, nu, the boxes and parameters() (echoed in
///    reports) never change.

#include <string>
#include <utility>
#include <vector>

#include "tcbench/box.hpp"
#include "tcbench/linalg.hpp"

namespace tcbench {

/// A named scalar parameter of a model, echoed in reports.
struct Parameter {
  std::string name;
  double value;
};

class System {
 public:
  virtual ~System() = default;

  /// The name it is registered under (systems/catalog.hpp), e.g. "orbital".
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int nx() const { return nx_; }
  [[nodiscard]] int nu() const { return nu_; }
  [[nodiscard]] const Box& state_box() const { return state_box_; }
  [[nodiscard]] const Box& input_box() const { return input_box_; }
  [[nodiscard]] const std::vector<Parameter>& parameters() const { return parameters_; }

  /// x_next = f(x, u).
  virtual void step(const VectorView& x, const VectorView& u, VectorOut x_next) const = 0;
  /// x_next = f(x, u), A = df/dx (nx x nx), B = df/du (nx x nu).
  virtual void linearize(const VectorView& x, const VectorView& u, VectorOut x_next, MatrixOut A,
                         MatrixOut B) const = 0;
  /// H = Hessian of lambda' f(x, u) with respect to z = (x, u): a dense symmetric
  /// (nx+nu) x (nx+nu) matrix, what Ipopt's exact Lagrangian Hessian needs.
  virtual void lambda_hessian(const VectorView& x, const VectorView& u, const VectorView& lambda,
                              MatrixOut H) const = 0;

  /// Convenience form of step() that allocates; not for hot paths.
  [[nodiscard]] Vector f(const VectorView& x, const VectorView& u) const {
    Vector out(nx_);
    step(x, u, out);
    return out;
  }

 protected:
  System(std::string name, int nx, int nu, Box state_box, Box input_box, std::vector<Parameter> parameters)
      : name_(std::move(name)),
        nx_(nx),
        nu_(nu),
        state_box_(std::move(state_box)),
        input_box_(std::move(input_box)),
        parameters_(std::move(parameters)) {}

 private:
  std::string name_;
  int nx_;
  int nu_;
  Box state_box_;
  Box input_box_;
  std::vector<Parameter> parameters_;
};

}  // namespace tcbench
