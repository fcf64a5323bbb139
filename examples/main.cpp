// The example's program: the tcbench command line with the pendulum and scaled-lqr added.
#include <tcbench/cli/main.hpp>

#include "extensions.hpp"

TCBENCH_MAIN(example::register_all)
