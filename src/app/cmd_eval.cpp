// placeholder until the eval subcommand lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int cmd_eval(int argc, char** argv) { util::fail("eval: not implemented yet"); }
}  // namespace app
