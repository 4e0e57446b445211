// placeholder until bench env lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int bench_env(int argc, char** argv) { util::fail("bench env: not implemented yet"); }
}  // namespace app
