// placeholder until bench train lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int bench_train(int argc, char** argv) { util::fail("bench train: not implemented yet"); }
}  // namespace app
