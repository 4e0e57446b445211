// ./paco_mt10 render: deterministic episodes of a checkpoint's policy (or of the scripted
// experts) rendered headless to an MP4, a GIF or PNG frames. The rendering lives in src/render
// (env/ and util/ only), the checkpoint -> actions glue in src/train/render_clips.
#include <omp.h>

#include <cxxopts.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "env/registry.h"
#include "env/vec_env.h"
#include "render/gl_context.h"
#include "render/rollout.h"
#include "render/video_writer.h"
#include "run/checkpoint.h"
#include "train/benchmark_key.h"
#include "train/render_clips.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/text.h"

namespace app {

namespace {

// "a,b,c" -> numbers; a bad entry is a one-line error
std::vector<float> parse_floats(const std::string& text, const char* flag) {
  std::vector<float> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      v.push_back(std::stof(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      util::fail("render: %s '%s': '%s' is not a number", flag, text.c_str(), item.c_str());
    }
  }
  if (v.empty()) util::fail("render: %s needs comma-separated numbers", flag);
  return v;
}

// "WxH" -> width, height in 16..4096
void parse_size(const std::string& text, int* w, int* h) {
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", w, &x, h, &extra) != 3 || (x != 'x' && x != 'X') ||
      *w < 16 || *h < 16 || *w > 4096 || *h > 4096)
    util::fail("render: --size '%s': expected WxH with each side in 16..4096 (e.g. 480x480)",
               text.c_str());
}

// the task indices (into names) that --task picks: one name or "all"
std::vector<int> pick_tasks(const std::string& task, const std::vector<std::string>& names) {
  std::vector<int> picked;
  if (task == "all") {
    for (size_t t = 0; t < names.size(); ++t) picked.push_back((int)t);
    return picked;
  }
  std::string name = task;
  if (name.size() > 3 && name.compare(name.size() - 3, 3, "-v2") == 0) name.resize(name.size() - 3);
  for (size_t t = 0; t < names.size(); ++t)
    if (names[t] == name) return {(int)t};
  std::vector<std::string> near = names;
  near.insert(near.begin(), "all");
  util::fail("render: --task '%s' is not a task of the benchmark (all, or one of its %zu tasks)%s",
             task.c_str(), names.size(), util::did_you_mean(name, near).c_str());
}

}  // namespace

int cmd_render(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 render",
                        "Render deterministic episodes (headless) to an MP4, a GIF or PNG frames.");
  opts.add_options()("ckpt", "checkpoint whose policy acts (deterministic actions)",
                     cxxopts::value<std::string>())("run", "run folder: its latest checkpoint",
                                                    cxxopts::value<std::string>())(
      "scripted", "the scripted experts act instead of a policy")(
      "benchmark",
      "mt10, mt50, mt1:<task> or a comma list of task names: the tasks --task "
      "picks from (default: mt10 for --scripted, else the checkpoint's; a "
      "checkpoint of another benchmark is refused)",
      cxxopts::value<std::string>())(
      "task", "a task of the benchmark, or all (its tasks tiled into a grid)",
      cxxopts::value<std::string>()->default_value("all"))(
      "episodes", "episodes per task, one after another",
      cxxopts::value<int>()->default_value("1"))(
      "task-vector",
      "--w a,b,...: a task vector w for the policy (comma-separated, K values; "
      "every rendered task acts with it)",
      cxxopts::value<std::string>())("out", "output: F.mp4 (H.264), F.gif, or DIR/ (PNG frames)",
                                     cxxopts::value<std::string>())(
      "size", "one task's frame, WxH", cxxopts::value<std::string>()->default_value("480x480"))(
      "camera",
      "camera name: corner, topview, behindGripper (our scenes), free; with --assets "
      "the genuine scenes' cameras",
      cxxopts::value<std::string>()->default_value("corner"))(
      "assets",
      "a Meta-World V2 assets folder: render on the genuine scenes ('ours': our "
      "scenes; default: the scenes the checkpoint was trained on)",
      cxxopts::value<std::string>())(
      "seed", "seed of the episodes' task vectors (default: 0 for --scripted, else the run's)",
      cxxopts::value<uint64_t>())("max-steps",
                                  "steps per episode (default: 150 for --scripted, else the run's "
                                  "episode_length)",
                                  cxxopts::value<int>())("stride", "a frame every N steps",
                                                         cxxopts::value<int>()->default_value("1"))(
      "fps", "frames per second of the video (a step is 12.5 ms: 80 is real time)",
      cxxopts::value<int>()->default_value("40"))("no-caption", "frames without the caption box")(
      "threads", "OpenMP threads (simulation and policy)",
      cxxopts::value<int>()->default_value("1"))("h,help", "show the flags");
  // cxxopts takes no one-letter long flags: --w is --task-vector
  std::vector<std::string> spelled(argv, argv + argc);
  std::vector<char*> args;
  for (auto& p : spelled) {
    if (p == "--w" || p.rfind("--w=", 0) == 0) p = "--task-vector" + p.substr(3);
    args.push_back(&p[0]);
  }
  argv = args.data();
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("render: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("render: unexpected argument '%s'", a.unmatched()[0].c_str());

  // what acts: exactly one of a checkpoint, a run, the scripted experts
  const int sources = (int)(a.count("ckpt") + a.count("run") + a.count("scripted"));
  if (sources != 1) util::fail("render: give exactly one of --ckpt FILE, --run DIR or --scripted");
  if (!a.count("out")) util::fail("render: --out F.mp4 | F.gif | DIR/ is required");
  const std::string out = a["out"].as<std::string>();
  const render::VideoFormat format = render::video_format(out);
  int width = 0, height = 0;
  parse_size(a["size"].as<std::string>(), &width, &height);
  const int episodes = a["episodes"].as<int>(), stride = a["stride"].as<int>();
  const int fps = a["fps"].as<int>(), threads = a["threads"].as<int>();
  if (episodes < 1 || episodes > 1000)
    util::fail("render: --episodes must be in 1..1000 (got %d)", episodes);
  if (stride < 1) util::fail("render: --stride must be >= 1 (got %d)", stride);
  if (fps < 1 || fps > 240) util::fail("render: --fps must be in 1..240 (got %d)", fps);
  if (threads < 1 || threads > 1024)
    util::fail("render: --threads must be in 1..1024 (got %d)", threads);
  if (a.count("max-steps")) {
    const int m = a["max-steps"].as<int>();
    if (m < 1 || m > 500) util::fail("render: --max-steps must be in 1..500 (got %d)", m);
  }
  if (a.count("task-vector") && a.count("scripted"))
    util::fail("render: --w sets a policy's task vector; it needs --ckpt or --run");
  // what cannot work is said before anything is loaded
  if (!render::available()) util::fail("render: %s", render::missing_reason().c_str());
  if (format != render::VideoFormat::png_dir && render::find_ffmpeg().empty())
    util::fail(
        "render: %s output needs the ffmpeg program (Debian package ffmpeg); or write PNG "
        "frames with --out DIR/",
        format == render::VideoFormat::mp4 ? "MP4" : "GIF");
  omp_set_num_threads(threads);

  // the envs and who acts in them
  std::unique_ptr<env::VecEnv> venv;
  std::vector<std::string> labels;
  std::vector<int32_t> task_ids;  // (N) the policy's task index of each instance
  Policy policy;
  render::ActionFn act;
  bool genuine = false;
  std::string source;
  if (a.count("scripted")) {
    env::VecEnvConfig vc;
    vc.benchmark =
        benchmark_of_text(a.count("benchmark") ? a["benchmark"].as<std::string>() : "mt10");
    const std::vector<std::string>& names = vc.benchmark.tasks();
    const std::vector<int> picked = pick_tasks(a["task"].as<std::string>(), names);
    // the streams `scripted --benchmark B --seed S` gives each task (stream id = its position)
    for (int t : picked) {
      vc.tasks.push_back(names[t]);
      vc.stream_ids.push_back((uint64_t)t);
      labels.push_back(names[t]);
    }
    vc.seed = a.count("seed") ? a["seed"].as<uint64_t>() : 0;
    vc.max_steps = a.count("max-steps") ? a["max-steps"].as<int>() : 150;
    vc.assets = a.count("assets") && a["assets"].as<std::string>() != "ours"
                    ? a["assets"].as<std::string>()
                    : "";
    vc.variation = env::Variation::mt10_rand;
    vc.threads = threads;
    genuine = !vc.assets.empty();
    venv = std::make_unique<env::VecEnv>(vc);
    act = [](env::VecEnv& v, float* actions) {
      for (int i = 0; i < v.size(); ++i) {
        double x[4];
        v.instance(i).task().expert(v.obs_double(i), x);
        for (int k = 0; k < 4; ++k) actions[(size_t)i * 4 + k] = (float)x[k];
      }
    };
    source = "scripted experts";
  } else {
    std::string ckpt;
    if (a.count("run")) {
      const std::string dir = a["run"].as<std::string>();
      ckpt = read_latest(dir + "/ckpt");
      if (ckpt.empty())
        util::fail("%s/ckpt/latest: missing (no checkpoint in this run yet)", dir.c_str());
    } else {
      ckpt = a["ckpt"].as<std::string>();
    }
    policy = load_policy(ckpt, a.count("benchmark") ? a["benchmark"].as<std::string>() : "");
    TrainConfig& c = policy.setup->train;
    if (a.count("assets"))
      c.assets = a["assets"].as<std::string>() == "ours" ? "" : a["assets"].as<std::string>();
    const std::vector<std::string> names = policy.setup->backend->task_names();
    const std::vector<int> picked = pick_tasks(a["task"].as<std::string>(), names);
    // a given w replaces the rendered tasks' own
    if (a.count("task-vector")) {
      int K = 0;
      policy.learner->task_vectors(&K);
      const std::vector<float> w = parse_floats(a["task-vector"].as<std::string>(), "--w");
      if (K == 0)
        util::fail("render: --w: the checkpoint's method (%s) has no task vector w",
                   c.preset.c_str());
      if ((int)w.size() != K)
        util::fail("render: --w has %zu values; the checkpoint's w has K = %d", w.size(), K);
      for (int t : picked) policy.learner->set_task_vector(t, w.data(), K);
    }
    for (int t : picked) {
      task_ids.push_back((int32_t)t);
      labels.push_back(names[t] + (a.count("task-vector") ? " (given w)" : ""));
    }
    const uint64_t seed = a.count("seed") ? a["seed"].as<uint64_t>() : (uint64_t)c.seed;
    const int max_steps =
        a.count("max-steps") ? a["max-steps"].as<int>() : std::min(c.episode_length, 500);
    venv = policy_envs(c, picked, names, seed, max_steps, threads);
    genuine = !c.assets.empty();
    act = policy_actions(*policy.learner, task_ids);
    source = c.preset + " policy of " + ckpt;
  }

  render::RolloutOptions o;
  o.width = width;
  o.height = height;
  o.camera = a["camera"].as<std::string>();
  o.episodes = episodes;
  o.stride = stride;
  o.caption = !a.count("no-caption");
  o.genuine_scenes = genuine;
  int cols = 1, rows = 1;
  render::grid_shape(venv->size(), &cols, &rows);
  render::VideoWriter writer(out, cols * width, rows * height, fps);
  auto sink = [&writer](const uint8_t* rgb, int, int) { writer.add_frame(rgb); };
  render::RolloutResult r = render::render_rollouts(*venv, labels, act, o, sink);
  writer.close();

  const int tiles = venv->size();
  std::printf("render: %s, %d task%s x %d episode%s of %d steps: %d frames of %dx%d -> %s\n",
              source.c_str(), tiles, tiles == 1 ? "" : "s", episodes, episodes == 1 ? "" : "s",
              venv->max_steps(), r.frames, r.frame_width, r.frame_height, out.c_str());
  const int drawn = std::max(1, r.frames * tiles);
  std::printf(
      "render: %s on %s: %.1f ms per %dx%d tile drawn and read back (%.1f ms CPU), "
      "%.1f s in all\n",
      render::backend_name(), r.gl_renderer.c_str(), 1000.0 * r.render_seconds / drawn, width,
      height, 1000.0 * r.render_cpu_seconds / drawn, r.total_seconds);
  for (int i = 0; i < tiles; ++i)
    std::printf("  %-22s success %d of %d, mean return %.1f\n", labels[i].c_str(), r.successes[i],
                episodes, r.returns[i]);
  return 0;
}

}  // namespace app
