// ./paco_mt10 tasks: a benchmark's task list (position, name, vector size, implemented in this
// build) and where its goals come from; --vectors F.csv writes its 50 goal vectors per task in the
// format of Meta-World's seed-0 vector files (../shared/spec/mt50_seed0_task_vectors.csv).
#include <cxxopts.hpp>

#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "env/benchmark.h"
#include "env/registry.h"
#include "env/task_vectors.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

int cmd_tasks(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 tasks", "a benchmark's tasks and goal vectors");
  opts.add_options()("benchmark", "mt10, mt50, mt1:<task> or a comma list of task names",
                     cxxopts::value<std::string>()->default_value("mt10"))(
      "vectors", "write the benchmark's task vectors to this CSV file",
      cxxopts::value<std::string>())("h,help", "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("tasks: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("tasks: unexpected argument '%s'", a.unmatched()[0].c_str());
  const env::Benchmark bench = env::Benchmark::parse(a["benchmark"].as<std::string>());
  if (a.count("vectors")) util::check_output_path(a["vectors"].as<std::string>(), "tasks");

  // the list, one line per task
  std::printf("benchmark %s: %d task(s), goals of %s\n", bench.text().c_str(), bench.size(),
              bench.goals_text().c_str());
  for (int t = 0; t < bench.size(); ++t) {
    const std::string& name = bench.tasks()[t];
    std::printf(
        "  %2d  %-26s vector %d  %s\n", t, name.c_str(), env::sampling_spec(name)->vec_dim,
        env::mt50_task_available(env::mt50_index(name)) ? "implemented" : "not implemented");
  }
  if (a.count("vectors")) {
    const std::string path = a["vectors"].as<std::string>(), text = env::task_vectors_csv(bench);
    util::write_file_atomic(path, text.data(), text.size());
    std::printf("wrote %d rows to %s\n", bench.size() * env::kGoalsPerTask, path.c_str());
  }
  return 0;
}

}  // namespace app
