#pragma once
/// \file extend.hpp
/// Everything a program of your own needs to bring a system and a terminal-cost strategy to tcbench
/// and run its command line (docs/extending.md), in one include:
///
///   a system      make_autodiff_system + register_system (systems/autodiff_system.hpp,
///                 systems/catalog.hpp), or a System of your own (system.hpp)
///   a strategy    an option table, a training function and a codec: TabledStrategy (terminal/
///                 tabled_strategy.hpp, option_table.hpp, cost_codec.hpp), with the certificate
///                 (terminal/certificate.hpp) and the tools the built-ins certify with: Omega's
///                 automatic default, sampling, the local LQR analysis, horizon formulas, LQR, the
///                 OCP solvers and the closed loop
///   a main        declare_program (program.hpp) and TCBENCH_MAIN (cli/main.hpp, in tcbench::cli)
///
/// These are the installed headers; the rest of tcbench (sweeper, suites, reports, file formats) is
/// not installed and may change between versions without breaking your build. Prefer the library's
/// compiled helpers to instantiating heavy Eigen templates yourself: a file that calls
/// lqr_local::max_generalized_eigenvalue and lqr_local::min_eigenvalue instead of Eigen's eigensolvers
/// compiles about 10 s faster (docs/extending.md, "Build time").

#include "tcbench/box.hpp"
#include "tcbench/cli/main.hpp"
#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/program.hpp"
#include "tcbench/random.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/stage_cost.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/system.hpp"
#include "tcbench/systems/autodiff_system.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/auto_defaults.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "tcbench/terminal/tabled_strategy.hpp"
#include "tcbench/terminal/terminal_cost.hpp"
