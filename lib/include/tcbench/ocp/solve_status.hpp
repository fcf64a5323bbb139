#pragma once
/// \file ocp/solve_status.hpp
/// Outcome of one OCP solve. Every Ipopt return code maps to exactly one value.

#include <string_view>

namespace tcbench {

enum class SolveStatus {
  kSuccess,                    ///< Ipopt Solve_Succeeded
  kAcceptable,                 ///< Solved_To_Acceptable_Level
  kInfeasible,                 ///< Infeasible_Problem_Detected
  kSearchDirectionTooSmall,    ///< Search_Direction_Becomes_Too_Small
  kDivergingIterates,          ///< Diverging_Iterates
  kUserStop,                   ///< User_Requested_Stop
  kFeasiblePointFound,         ///< Feasible_Point_Found
  kMaxIterations,              ///< Maximum_Iterations_Exceeded
  kRestorationFailed,          ///< Restoration_Failed
  kStepComputationError,       ///< Error_In_Step_Computation
  kMaxCpuTime,                 ///< Maximum_CpuTime_Exceeded
  kNotEnoughDegreesOfFreedom,  ///< Not_Enough_Degrees_Of_Freedom
  kInvalidProblemDefinition,   ///< Invalid_Problem_Definition
  kInvalidOption,              ///< Invalid_Option
  kInvalidNumberDetected,      ///< Invalid_Number_Detected (NaN or Inf in a function value)
  kUnrecoverableException,     ///< Unrecoverable_Exception
  kNonIpoptException,          ///< NonIpopt_Exception_Thrown
  kInsufficientMemory,         ///< Insufficient_Memory
  kInternalError,              ///< Internal_Error
  kInvalidInput,               ///< not solved: the initial state was non-finite or had the wrong size
};

/// Stable snake_case name, used in CSV rows and JSON.
std::string_view to_string(SolveStatus status);

/// True for the outcomes whose solution the closed loop applies (success and acceptable level).
constexpr bool is_usable(SolveStatus s) {
  return s == SolveStatus::kSuccess || s == SolveStatus::kAcceptable;
}

}  // namespace tcbench
