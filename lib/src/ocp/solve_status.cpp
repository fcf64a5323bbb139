#include "tcbench/ocp/solve_status.hpp"

namespace tcbench {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSuccess:
      return "success";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kSearchDirectionTooSmall:
      return "search_direction_too_small";
    case SolveStatus::kDivergingIterates:
      return "diverging_iterates";
    case SolveStatus::kUserStop:
      return "user_stop";
    case SolveStatus::kFeasiblePointFound:
      return "feasible_point_found";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kRestorationFailed:
      return "restoration_failed";
    case SolveStatus::kStepComputationError:
      return "step_computation_error";
    case SolveStatus::kMaxCpuTime:
      return "max_cpu_time";
    case SolveStatus::kNotEnoughDegreesOfFreedom:
      return "not_enough_degrees_of_freedom";
    case SolveStatus::kInvalidProblemDefinition:
      return "invalid_problem_definition";
    case SolveStatus::kInvalidOption:
      return "invalid_option";
    case SolveStatus::kInvalidNumberDetected:
      return "invalid_number_detected";
    case SolveStatus::kUnrecoverableException:
      return "unrecoverable_exception";
    case SolveStatus::kNonIpoptException:
      return "non_ipopt_exception";
    case SolveStatus::kInsufficientMemory:
      return "insufficient_memory";
    case SolveStatus::kInternalError:
      return "internal_error";
    case SolveStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

}  // namespace tcbench
