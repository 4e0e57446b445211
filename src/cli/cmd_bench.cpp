// bench env | update | train: dispatch to the benchmark of one part of the pipeline.
#include <cstring>
#include <string>

#include "cli/commands.h"
#include "util/error.h"

namespace app {

int cmd_bench(int argc, char** argv) {
  if (argc < 2) util::fail("bench: name what to measure: bench env | update | train");
  std::string what = argv[1];
  if (what == "env") return bench_env(argc - 1, argv + 1);
  if (what == "update") return bench_update(argc - 1, argv + 1);
  if (what == "train") return bench_train(argc - 1, argv + 1);
  util::fail("bench: unknown benchmark '%s' (expected env, update or train)", what.c_str());
}

}  // namespace app
