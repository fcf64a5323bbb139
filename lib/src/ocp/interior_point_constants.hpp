#pragma once
// Private: Ipopt 3.11's default algorithmic constants used by interior_point.cpp and
// interior_point_line_search.cpp, named after the Ipopt options they stand for.

#include <limits>

namespace tcbench::detail {

inline constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// Scaling and initialisation.
inline constexpr double kScalingMinValue = 1e-8;   // nlp_scaling_min_value
inline constexpr double kBoundMultInitVal = 1.0;   // bound_mult_init_val
inline constexpr double kConstrMultInitMax = 1e3;  // constr_mult_init_max
inline constexpr double kWarmMultInitMax = 1e6;    // warm_start_mult_init_max

// Error scaling and termination.
inline constexpr double kSMax = 100.0;                    // s_max
inline constexpr double kDualInfTol = 1.0;                // dual_inf_tol
inline constexpr double kConstrViolTol = 1e-4;            // constr_viol_tol
inline constexpr double kComplInfTol = 1e-4;              // compl_inf_tol
inline constexpr int kAcceptableIter = 15;                // acceptable_iter
inline constexpr double kAcceptableDualInfTol = 1e10;     // acceptable_dual_inf_tol
inline constexpr double kAcceptableConstrViolTol = 1e-2;  // acceptable_constr_viol_tol
inline constexpr double kAcceptableComplInfTol = 1e-2;    // acceptable_compl_inf_tol
inline constexpr double kDivergingIteratesTol = 1e20;     // diverging_iterates_tol

// Barrier parameter and the bound multipliers.
inline constexpr double kBarrierTolFactor = 10.0;   // barrier_tol_factor (kappa_epsilon)
inline constexpr double kMuLinearDecrease = 0.2;    // mu_linear_decrease_factor (kappa_mu)
inline constexpr double kMuSuperlinearPower = 1.5;  // mu_superlinear_decrease_power (theta_mu)
inline constexpr double kTauMin = 0.99;             // tau_min
inline constexpr double kKappaD = 1e-5;             // kappa_d
inline constexpr double kKappaSigma = 1e10;         // kappa_sigma

// Inertia correction.
inline constexpr double kFirstHessianPerturbation = 1e-4;  // first_hessian_perturbation
inline constexpr double kMinHessianPerturbation = 1e-20;   // min_hessian_perturbation
inline constexpr double kMaxHessianPerturbation = 1e40;    // max_hessian_perturbation
inline constexpr double kPerturbDecFact = 1.0 / 3.0;       // perturb_dec_fact
inline constexpr double kPerturbIncFact = 8.0;             // perturb_inc_fact
inline constexpr double kPerturbIncFactFirst = 100.0;      // perturb_inc_fact_first

// Linear solves.
inline constexpr double kResidualRatioMax = 1e-10;  // residual_ratio_max
inline constexpr int kMaxRefinementSteps = 10;      // max_refinement_steps
inline constexpr double kMaxCond = 1e6;             // the bound on ||x|| / ||b|| in Ipopt's residual ratio

// Line search.
inline constexpr double kAlphaRedFactor = 0.5;             // alpha_red_factor
inline constexpr double kKappaSoc = 0.99;                  // kappa_soc
inline constexpr double kTinyStepTol = 10.0 * kEpsilon;    // tiny_step_tol
inline constexpr double kTinyStepYTol = 1e-2;              // tiny_step_y_tol
inline constexpr double kSoftRestoReduction = 1.0 - 1e-4;  // soft_resto_pderror_reduction_factor
inline constexpr int kMaxSoftRestoIters = 10;              // max_soft_resto_iters

// Restoration phase.
inline constexpr double kRestoPenalty = 1000.0;                 // resto_penalty_parameter (rho)
inline constexpr double kRequiredInfeasibilityReduction = 0.9;  // required_infeasibility_reduction
inline constexpr double kBoundMultResetThreshold = 1000.0;      // bound_mult_reset_threshold

}  // namespace tcbench::detail
