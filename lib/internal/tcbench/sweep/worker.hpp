#pragma once
/// \file sweep/worker.hpp
/// Worker mode: how a sweep solves scenarios of a back end that is not thread-safe (Ipopt, whose
/// sequential MUMPS keeps global state) in parallel, in processes of their own (docs/architecture.md,
/// "Worker processes"). The sweep starts its executable again as `EXE --tcbench-sweep-worker`;
/// tcbench::main (cli/main.hpp) answers that argument by calling run_sweep_worker after the
/// program's setup, so the workers of a user's own tcbench::main executable know the user's systems
/// and strategies. A program that calls run_sweep itself and wants worker processes does the same
/// and passes self_worker_command() as SweepOptions::worker_command.

#include <string>
#include <string_view>
#include <vector>

namespace tcbench {

/// The argument that puts an executable into worker mode.
inline constexpr std::string_view kSweepWorkerFlag = "--tcbench-sweep-worker";

/// The command that starts this executable as a worker: {"/proc/self/exe", kSweepWorkerFlag}.
std::vector<std::string> self_worker_command();

/// The worker: answers jobs from the sweep that started it, one at a time, on file descriptor 3,
/// until the sweep closes it (returns 0) or dies (the worker then exits at once, whatever it is
/// doing). Never returns an error for a failed solve (that is an answer); a job it cannot read
/// gets an error answer.
int run_sweep_worker();

}  // namespace tcbench
