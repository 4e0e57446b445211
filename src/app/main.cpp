// ./paco_mt10 [SUBCOMMAND] [FLAGS]: with no subcommand it trains PaCo on MT10-rand (paper settings).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "app/commands.h"
#include "util/error.h"
#include "util/mujoco_handlers.h"

static void usage() {
  std::printf(
      "usage: paco_mt10 [train] [flags]      train (default: PaCo, MT10-rand, paper settings)\n"
      "       paco_mt10 eval --run DIR       evaluate a run's latest checkpoint\n"
      "       paco_mt10 scripted [flags]     scripted experts on MT10\n"
      "       paco_mt10 bench env|update|train [flags]\n"
      "       paco_mt10 SUBCOMMAND --help    flags of a subcommand\n");
}

int main(int argc, char** argv) {
  util::install_mujoco_handlers();
  try {
    // no subcommand, or a flag first: train
    if (argc < 2 || argv[1][0] == '-') {
      if (argc >= 2 && (!std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "--help")) ) {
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
