// ./paco_mt10 act-server --ckpt FILE (internal; run/peers/interop_metaworld.py starts it): the
// checkpoint's actor answering action requests over stdin/stdout, so that an environment outside
// this program (Meta-World 3 in Python) can be driven by exactly the policy `eval` runs.
// Protocol (little-endian, no framing beyond this): a request is int32 n (1..4096), then n int32
// task indices (in the checkpoint's benchmark order: MT10's by default), then n x obs_dim
// float32 observations; the answer is n x act_dim float32 actions (deterministic: tanh of the
// mean). EOF on stdin ends the server.
#include <cxxopts.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "train/from_checkpoint.h"
#include "train/trainer.h"
#include "util/error.h"

namespace app {

int cmd_act_server(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 act-server",
                        "a checkpoint's deterministic actor over stdin/stdout (internal)");
  opts.add_options()("ckpt", "checkpoint file", cxxopts::value<std::string>())("h,help",
                                                                               "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("act-server: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.count("ckpt")) util::fail("act-server: needs --ckpt FILE");
  const std::string ckpt = a["ckpt"].as<std::string>();

  // the learner as eval builds it: the run's resolved config from the checkpoint, then its state
  CheckpointReader r(ckpt);
  auto s = checkpoint_setup(r);
  s->table.set_text("threads", "1", "act-server");
  auto learner = s->backend->make_learner(s->train);
  learner->load(r, false);
  const int obs_dim = 39, act_dim = 4, tasks = learner->num_tasks();

  // the request loop: read a batch, answer it, flush
  std::vector<int32_t> task;
  std::vector<float> obs, act;
  for (;;) {
    int32_t n = 0;
    if (std::fread(&n, sizeof n, 1, stdin) != 1) break;  // EOF: done
    if (n < 1 || n > 4096) util::fail("act-server: request of %d rows (expected 1..4096)", n);
    task.resize(n);
    obs.resize((size_t)n * obs_dim);
    act.resize((size_t)n * act_dim);
    if (std::fread(task.data(), sizeof(int32_t), n, stdin) != (size_t)n ||
        std::fread(obs.data(), sizeof(float), obs.size(), stdin) != obs.size())
      util::fail("act-server: request cut short");
    for (int i = 0; i < n; ++i)
      if (task[i] < 0 || task[i] >= tasks || (i > 0 && task[i] < task[i - 1]))
        util::fail("act-server: task indices must be in [0, %d) and grouped in order", tasks);
    learner->act(obs.data(), task.data(), n, true, act.data());
    std::fwrite(act.data(), sizeof(float), act.size(), stdout);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace app
