#pragma once
/// \file program.hpp
/// The program that runs tcbench, as it declares itself: a name and a version, recorded in every
/// output directory it writes (environment.json, shard.json; docs/metrics.md) so that its numbers say
/// which code produced them, and compared by `tcbench run --resume`, which refuses a directory another
/// program or version wrote (its rows would mix with this one's). A user's program declares itself in
/// the setup function of TCBENCH_MAIN(setup) (tcbench/cli/main.hpp), beside its registrations:
///
///     void setup() {
///       tcbench::declare_program({"my-tcbench", "1.2.0"});
///       tcbench::register_system(...);
///     }
///
/// A program that declares nothing is recorded as the stock one: "tcbench" and tcbench's version (its
/// executable, which environment.json records as well, still tells it apart).

#include <string>

namespace tcbench {

struct ProgramInfo {
  std::string name;
  std::string version;
  friend bool operator==(const ProgramInfo&, const ProgramInfo&) = default;
};

/// Declares the running program. Thread-safe; a later declaration replaces an earlier one. Throws
/// tcbench::Error, declaring nothing, when the name is empty or not of [A-Za-z0-9_.-] or the version
/// is empty or not of [A-Za-z0-9_.+-] (both go into file names' neighbours and one-line messages).
void declare_program(ProgramInfo info);

/// What the program declared; {"tcbench", kVersion} until it declares anything.
ProgramInfo program_info();

/// "NAME VERSION" of program_info().
std::string program_text();

}  // namespace tcbench
