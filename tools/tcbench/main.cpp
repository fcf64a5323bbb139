// tcbench: the command line with the built-in systems and strategies (tools/include/tcbench/cli/main.hpp).
#include "tcbench/cli/main.hpp"

TCBENCH_MAIN()
