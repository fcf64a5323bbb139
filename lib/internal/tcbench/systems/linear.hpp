#pragma once
/// \file systems/linear.hpp
/// Linear system x+ = Ax + Bu given by matrices, with derivatives by hand (the Hessian is zero).
/// Used for closed-form tests (theory §7.2) and as the linearisation of nonlinear models.

#include <memory>
#include <string>

#include "tcbench/system.hpp"

namespace tcbench {

/// Throws tcbench::Error on inconsistent dimensions.
std::shared_ptr<const System> make_linear_system(std::string name, Matrix A, Matrix B, Box state_box,
                                                 Box input_box);

}  // namespace tcbench
