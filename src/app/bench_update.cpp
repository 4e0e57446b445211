// placeholder until bench update lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int bench_update(int argc, char** argv) { util::fail("bench update: not implemented yet"); }
}  // namespace app
