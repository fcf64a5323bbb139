// tcbench: the command line with the built-in systems and strategies (lib/include/tcbench/cli/main.hpp).
#include "tcbench/cli/main.hpp"

TCBENCH_MAIN()
