// ./paco_mt10 [SUBCOMMAND] [FLAGS]: with no subcommand it trains PaCo on MT10-rand (paper
// settings).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "util/error.h"
#include "util/mujoco_handlers.h"

static void usage() {
  std::printf(
      "usage: paco_mt10 [train] [flags]      train (default: PaCo, MT10-rand, paper settings)\n"
      "       paco_mt10 eval --run DIR       evaluate a run's latest checkpoint\n"
      "       paco_mt10 scripted [flags]     scripted experts (--benchmark B, default mt10)\n"
      "       paco_mt10 tasks [flags]        a benchmark's tasks; --vectors F.csv its goals\n"
      "       paco_mt10 render [flags]       render episodes to MP4 / GIF / PNG (headless)\n"
      "       paco_mt10 bench env|update|train [flags]\n"
      "       paco_mt10 analyse --run DIR    the w-space figures of a PaCo run\n"
      "       paco_mt10 summarize DIR...  tables, t-tests and curves of many runs (a sweep)\n"
      "       paco_mt10 export --ckpt FILE --out F.safetensors   the actor for other programs\n"
      "       paco_mt10 subspace --ckpt FILE policies on the w circle of a K = 2 PaCo model\n"
      "       paco_mt10 transfer --from CKPT --task T   a new task's w on a frozen Phi\n"
      "       paco_mt10 config --markdown    every config key, preset and profile (Markdown)\n"
      "       paco_mt10 sweep --plan P.json  a grid of runs, locally or on Slurm (docs/sweeps.md)\n"
      "       paco_mt10 SUBCOMMAND --help    flags of a subcommand\n");
}

// OpenMP threads spin while they wait by default. With another job on the cores (a second seed, an
// eval) that makes a 2-thread update 3.3x slower: two 2-thread PaCo updates side by side ran at
// 3.4 upd/s each spinning, 11.1 each waiting passively; alone, passive costs about 1.5 %.
// libgomp reads OMP_WAIT_POLICY before main, so unless the user chose a policy the program
// re-executes itself once with "passive" (PACO_OMP_WAIT_DEFAULTED marks that it did).
static void default_to_passive_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  setenv("PACO_OMP_WAIT_DEFAULTED", "1", 1);
  execv("/proc/self/exe", argv);
  // exec failed: carry on with the runtime's default (nothing else depends on it)
}

int main(int argc, char** argv) {
  default_to_passive_wait(argv);
  util::install_mujoco_handlers();
  try {
    // no subcommand, or a flag first: train
    if (argc < 2 || argv[1][0] == '-') {
      if (argc >= 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help"))) {
        usage();
        return 0;
      }
      char train_name[] = "train";
      argv[0] = train_name;
      return app::cmd_train(argc, argv);
    }
    std::string cmd = argv[1];
    if (cmd == "train") return app::cmd_train(argc - 1, argv + 1);
    if (cmd == "eval") return app::cmd_eval(argc - 1, argv + 1);
    if (cmd == "scripted") return app::cmd_scripted(argc - 1, argv + 1);
    if (cmd == "bench") return app::cmd_bench(argc - 1, argv + 1);
    if (cmd == "analyse" || cmd == "analyze") return app::cmd_analyse(argc - 1, argv + 1);
    if (cmd == "export") return app::cmd_export(argc - 1, argv + 1);
    if (cmd == "tasks") return app::cmd_tasks(argc - 1, argv + 1);
    // internal (not in the usage): run/peers/crosscheck_metaworld.sh's replay of recorded states
    if (cmd == "replay-states") return app::cmd_replay_states(argc - 1, argv + 1);
    // internal: a checkpoint's actor over stdin/stdout (run/peers/interop_metaworld.py)
    if (cmd == "act-server") return app::cmd_act_server(argc - 1, argv + 1);
    if (cmd == "config") return app::cmd_config(argc - 1, argv + 1);
    if (cmd == "render") return app::cmd_render(argc - 1, argv + 1);
    if (cmd == "summarize" || cmd == "summarise") return app::cmd_summarize(argc - 1, argv + 1);
    if (cmd == "sweep") return app::cmd_sweep(argc - 1, argv + 1);
    if (cmd == "subspace") return app::cmd_subspace(argc - 1, argv + 1);
    if (cmd == "transfer") return app::cmd_transfer(argc - 1, argv + 1);
    if (cmd == "help") {
      usage();
      return 0;
    }
    std::fprintf(stderr, "paco_mt10: error: unknown subcommand '%s' (try --help)\n", cmd.c_str());
    return 2;
  } catch (const util::Error& e) {
    std::fprintf(stderr, "paco_mt10: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paco_mt10: error: %s\n", e.what());
    return 2;
  }
}
