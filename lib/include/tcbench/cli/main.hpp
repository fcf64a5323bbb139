#pragma once
/// \file cli/main.hpp
/// The tcbench command line as a library (CMake target tcbench::cli). A program that registers its
/// own systems (register_system, tcbench/systems/catalog.hpp) and strategies (register_strategy,
/// tcbench/terminal/strategy.hpp) and then calls tcbench::main is the full CLI: `list`, `simulate`,
/// `train`, `run`, `merge`, `compare` and `horizon` know its names like the built-ins. The stock
/// `tcbench` executable is TCBENCH_MAIN() alone; docs/extending.md walks through a user's program.
///
/// The setup function runs for every verb and in the sweep's worker processes (sweep/worker.hpp), which
/// `run` checks before its first scenario: register everything there, not only for some verbs. It is
/// also where a program declares its name and version (tcbench::declare_program, tcbench/program.hpp),
/// which its output directories record.
///
/// Exit codes: 0 ok, 1 failure, 2 usage or input error (one line on stderr, "PROGRAM: message", PROGRAM
/// the file name of argv[0]: "tcbench: ..." for the stock binary).

#include <functional>

namespace tcbench {

/// Parses the command line and runs the verb it names.
int main(int argc, char** argv);

/// The same after `setup()` (the program's registrations), which runs under the same error handling:
/// a registration that throws tcbench::Error (a duplicate or empty name, a bad option table) prints
/// "PROGRAM: message" and returns 2 before any verb runs.
int main(int argc, char** argv, const std::function<void()>& setup);

}  // namespace tcbench

/// Defines the program's ::main as the tcbench CLI: `TCBENCH_MAIN()`, or `TCBENCH_MAIN(setup)` with a
/// function `void setup()` that registers the program's systems and strategies first.
#define TCBENCH_MAIN(...)                                                  \
  int main(int argc, char** argv) {                                        \
    return ::tcbench::main(argc, argv, [] { __VA_OPT__(__VA_ARGS__();) }); \
  }
