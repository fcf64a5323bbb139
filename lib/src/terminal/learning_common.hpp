#pragma once
// Private helpers shared by the learning strategies "avi" and "adp-pi": design matrices of the
// monomial basis and the certification step they share.

#include <memory>

#include "tcbench/basis.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/learned_terminal_options.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "terminal/strategy_support.hpp"

namespace tcbench::detail {

/// Phi (M x nb): row j = phi(states.col(j))'.
Matrix design_matrix(const MonomialBasis& basis, const Matrix& states);
/// l(x, 0) per column.
Vector state_costs(const Matrix& Q, const Matrix& states);
/// Columns of a then b.
Matrix hcat(const Matrix& a, const Matrix& b);

/// train_terminal of a learned strategy: run(problem, options), then certify(problem, options, run),
/// with the offline time of both.
template <class Options, class Run, class Certify>
TrainedTerminal run_and_certify(const Problem& problem, const Options& options, const Run& run,
                                const Certify& certify) {
  const Stopwatch watch;
  return with_offline_time(certify(problem, options, run(problem, options)), watch);
}

/// The not yet certified result of strategy `strategy` (no cost yet), after checking that the run to
/// certify is a finished run of this problem (`finished`); throws tcbench::Error otherwise.
TrainedTerminal uncertified(const std::string& strategy, bool finished);

/// The learned cost V of a finished run in `t` (whose certificate holds the strategy's own constants
/// and checks), certified with constant c by certify_learned_terminal on the evaluation set plus the
/// vertices of Omega (the run's `omega`, recorded in auto_options when it was auto); then the constant
/// certification_time_s (measured by `watch`) and the offline time: the run's `run_time_s` plus the
/// certification's.
TrainedTerminal certified_learned(const Problem& problem, const LearnedTerminalOptions& o,
                                  const OmegaChoice& omega, std::shared_ptr<const BasisTerminalCost> V,
                                  double c, const Matrix& eval, double run_time_s, const Stopwatch& watch,
                                  TrainedTerminal t);

}  // namespace tcbench::detail
