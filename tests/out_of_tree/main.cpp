#include <tcbench/cli/main.hpp>

#include "additions.hpp"

TCBENCH_MAIN(vdp::setup)
