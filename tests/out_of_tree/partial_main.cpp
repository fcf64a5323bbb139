// Deliberately wrong: registers only when the first argument is a verb, so that the worker processes
// of a sweep (started as `PROGRAM --tcbench-sweep-worker`) lack the plant and the strategy.
#include <string_view>
#include <tcbench/cli/main.hpp>

#include "additions.hpp"

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]).substr(0, 2) != "--") vdp::setup();
  return tcbench::main(argc, argv);
}
