// placeholder until the scripted subcommand lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int cmd_scripted(int argc, char** argv) { util::fail("scripted: not implemented yet"); }
}  // namespace app
