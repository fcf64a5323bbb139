#include "tcbench/program.hpp"

#include <fmt/format.h>

#include <mutex>

#include "named_registry.hpp"
#include "tcbench/error.hpp"
#include "tcbench/version.hpp"

namespace tcbench {
namespace {

std::mutex& program_mutex() {
  static std::mutex m;
  return m;
}

ProgramInfo& declared() {
  static ProgramInfo info{"tcbench", std::string(kVersion)};
  return info;
}

}  // namespace

void declare_program(ProgramInfo info) {
  if (!detail::is_registry_name(info.name)) {
    throw Error(
        fmt::format("declare_program: the name '{}' must be non-empty and of [A-Za-z0-9_.-]", info.name));
  }
  if (!detail::is_version_text(info.version)) {
    throw Error(
        fmt::format("declare_program: program '{}': the version '{}' must be non-empty and of "
                    "[A-Za-z0-9_.+-]",
                    info.name, info.version));
  }
  const std::lock_guard lock(program_mutex());
  declared() = std::move(info);
}

ProgramInfo program_info() {
  const std::lock_guard lock(program_mutex());
  return declared();
}

std::string program_text() {
  const ProgramInfo p = program_info();
  return p.name + " " + p.version;
}

}  // namespace tcbench
