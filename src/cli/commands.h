// The subcommands of ./paco_mt10. Each lives in its own file src/cli/cmd_<name>.cpp and parses its
// own flags (cxxopts). argv[0] is the subcommand name. Return value = process exit code.
#pragma once

namespace app {

int cmd_train(int argc, char** argv);     // train (the default with no arguments)
int cmd_eval(int argc, char** argv);      // eval --run DIR | --ckpt FILE
int cmd_scripted(int argc, char** argv);  // scripted experts on a benchmark (MT10 default)
int cmd_bench(int argc, char** argv);     // bench env | update | train
int cmd_analyse(int argc, char** argv);   // analyse --run DIR | --ckpt FILE | --eval-json F
int cmd_export(int argc, char** argv);    // export --ckpt FILE --out actor.safetensors
int cmd_tasks(int argc, char** argv);     // tasks --benchmark B [--vectors F.csv]
// internal: our task code on states recorded from Meta-World 3 (run/peers/crosscheck_metaworld.sh)
int cmd_replay_states(int argc, char** argv);
// internal: a checkpoint's deterministic actor over stdin/stdout (run/peers/interop_metaworld.py)
int cmd_act_server(int argc, char** argv);
int cmd_config(int argc, char** argv);     // config --markdown: the key, preset, profile tables
int cmd_render(int argc, char** argv);     // render episodes to a video (cmd_render.cpp)
int cmd_summarize(int argc, char** argv);  // summarize SWEEP_DIR|RUN_DIR...: tables, tests, curves
int cmd_sweep(int argc, char** argv);      // sweep --plan PLAN.json: a grid of runs (cmd_sweep.cpp)
int cmd_subspace(int argc, char** argv);   // subspace --ckpt FILE: policies on the w circle
int cmd_transfer(int argc, char** argv);   // transfer --from CKPT --task T: a new w on frozen Phi

// bench subcommands (src/bench/bench_<what>.cpp); argv[0] is "env" / "update" / "train"
int bench_env(int argc, char** argv);
int bench_update(int argc, char** argv);
int bench_train(int argc, char** argv);

}  // namespace app
