// placeholder until the train subcommand lands (see its issue)
#include "app/commands.h"
#include "util/error.h"

namespace app {
int cmd_train(int argc, char** argv) { util::fail("train: not implemented yet"); }
}  // namespace app
