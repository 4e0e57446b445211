// Headless rendering (src/render) and the render subcommand: frames of the asked size whose
// pixels follow the hand and the camera, the caption, the PNG writer, tiling, and the one-line
// errors of bad flags and missing files. The cases that draw skip, saying why, where this
// machine cannot make a GL context (or the build has no GL, or ffmpeg is missing).
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#ifdef PACO_HAVE_ZLIB
#include <zlib.h>
#endif

#include "child_process.h"
#include "env/registry.h"
#include "env/sawyer.h"
#include "env/task_vectors.h"
#include "env/vec_env.h"
#include "render/gl_context.h"
#include "render/rollout.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"
#include "scratch.h"
#include "util/error.h"
#include "util/fs.h"

namespace {

// a GL context for this test binary, or why there is none (printed once per case that skips)
render::GlContext* gl_or_skip() {
  static std::unique_ptr<render::GlContext> gl;
  static std::string why;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      gl = render::GlContext::create();
    } catch (const util::Error& e) {
      why = e.what();
    }
  }
  if (!gl) MESSAGE("skipped: no GL context: " << why);
  return gl.get();
}

// run the main binary with arguments (a shell line); exit code, and stdout+stderr in *out
int run(const std::string& args, std::string* out, const std::string& env = "") {
  std::string cmd = (env.empty() ? "" : env + " ") + PACO_MAIN_BINARY + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  out->clear();
  while (size_t n = fread(buf, 1, sizeof(buf), p)) out->append(buf, n);
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// a one-line error: exit 2, one line, naming what is wrong (env: "VAR=value" for the child)
void check_one_line_error(const std::string& args, const std::string& expect,
                          const std::string& env = "") {
  std::string out;
  const int rc = run(args, &out, env);
  INFO("paco_mt10 " << args << " -> " << out);
  CHECK(rc == 2);
  CHECK(out.find("paco_mt10: error: ") == 0);
  CHECK(out.find('\n') == out.size() - 1);
  CHECK(out.find(expect) != std::string::npos);
}

// pixels (bytes) where two images differ
long differing(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  REQUIRE(a.size() == b.size());
  long n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// one task's scene, reset to its first MT10 vector
std::unique_ptr<env::SawyerEnv> make_env(const std::string& task, double obs[39]) {
  auto t = env::make_task(task);
  const std::string path = env::scene_path(*t, "");
  auto e = std::make_unique<env::SawyerEnv>(std::move(t), env::load_model(path), path);
  const std::vector<double> vecs = env::mt10_task_vectors(0);
  e->reset(&vecs[(size_t)env::mt10_index(task) * env::kGoalsPerTask * 6], obs);
  return e;
}

}  // namespace

TEST_CASE("grid_shape: few blank tiles, landscape frames") {
  int c = 0, r = 0;
  render::grid_shape(1, &c, &r);
  CHECK((c == 1 && r == 1));
  render::grid_shape(3, &c, &r);
  CHECK((c == 3 && r == 1));
  render::grid_shape(4, &c, &r);
  CHECK((c == 2 && r == 2));
  render::grid_shape(10, &c, &r);
  CHECK((c == 5 && r == 2));
  for (int n = 1; n <= 50; ++n) {
    render::grid_shape(n, &c, &r);
    CHECK(c * r >= n);
    CHECK(c * (r - 1) < n);  // no blank row
  }
}

TEST_CASE("caption_text: task, episode, step, reward, success so far") {
  std::string t = render::caption_text("reach", 1, 3, 37, 4.214, 30);
  CHECK(t.find("reach") == 0);
  CHECK(t.find("ep 2/3") != std::string::npos);
  CHECK(t.find("step 37") != std::string::npos);
  CHECK(t.find("reward 4.21") != std::string::npos);
  CHECK(t.find("success at step 30") != std::string::npos);
  t = render::caption_text("push", 0, 1, 0, 0.0, -1);
  CHECK(t.find("ep 1/") == std::string::npos);
  CHECK(t.find("reward -") != std::string::npos);
  CHECK(t.find("success no") != std::string::npos);
}

TEST_CASE("write_png: header, size and pixels read back") {
  const std::string dir = test_util::scratch_dir("paco_test_render", "png");
  const int w = 7, h = 5;
  std::vector<uint8_t> rgb((size_t)w * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = (uint8_t)(i * 37 + 11);
  render::write_png(dir + "/a.png", rgb.data(), w, h);
  int pw = 0, ph = 0;
  REQUIRE(render::png_size(dir + "/a.png", &pw, &ph));
  CHECK(pw == w);
  CHECK(ph == h);
  CHECK_FALSE(render::png_size(dir + "/none.png", &pw, &ph));
  // the IDAT stream inflates to the rows, each after a filter byte 0
  const std::string f = test_util::slurp(dir + "/a.png");
  const size_t at = f.find("IDAT");
  REQUIRE(at != std::string::npos);
  const uint32_t len = (uint8_t)f[at - 4] << 24 | (uint8_t)f[at - 3] << 16 |
                       (uint8_t)f[at - 2] << 8 | (uint8_t)f[at - 1];
  std::vector<uint8_t> raw((size_t)(w * 3 + 1) * h);
#ifdef PACO_HAVE_ZLIB
  uLongf n = raw.size();
  REQUIRE(uncompress(raw.data(), &n, (const Bytef*)f.data() + at + 4, len) == Z_OK);
  REQUIRE(n == raw.size());
#else
  // stored deflate blocks: 2-byte zlib header, then 5-byte block headers before each block
  size_t in = at + 4 + 2, out = 0;
  while (out < raw.size()) {
    const size_t blen = (uint8_t)f[in + 1] | (uint8_t)f[in + 2] << 8;
    std::memcpy(raw.data() + out, f.data() + in + 5, blen);
    in += 5 + blen;
    out += blen;
  }
  CHECK(len > raw.size());
#endif
  for (int y = 0; y < h; ++y) {
    CHECK(raw[(size_t)y * (w * 3 + 1)] == 0);
    CHECK(std::memcmp(&raw[(size_t)y * (w * 3 + 1) + 1], &rgb[(size_t)y * w * 3], w * 3) == 0);
  }
}

TEST_CASE("video_format: by the output's name") {
  CHECK(render::video_format("a/b.mp4") == render::VideoFormat::mp4);
  CHECK(render::video_format("b.gif") == render::VideoFormat::gif);
  CHECK(render::video_format("frames/") == render::VideoFormat::png_dir);
  CHECK_THROWS_AS(render::video_format("clip.avi"), util::Error);
}

TEST_CASE("SceneRenderer: the picture follows the hand, differs between cameras; the caption") {
  if (!gl_or_skip()) return;
  double obs[39];
  auto e = make_env("reach", obs);
  const mjModel* m = e->sim().m;
  const int w = 96, h = 72;
  render::SceneRenderer corner(m, w, h, "corner", render::GeomGroups::ours, "reach.xml");
  render::SceneRenderer top(m, w, h, "topview", render::GeomGroups::ours, "reach.xml");
  std::vector<uint8_t> a((size_t)w * h * 3), a2(a.size()), b(a.size()), moved(a.size());
  corner.render(e->sim().d, "", a.data());
  corner.render(e->sim().d, "", a2.data());
  top.render(e->sim().d, "", b.data());
  // the same state twice: the same picture; another camera: another picture
  CHECK(differing(a, a2) == 0);
  CHECK(differing(a, b) > (long)a.size() / 4);
  // not a blank frame: many distinct colours
  long distinct = 0;
  for (size_t i = 3; i < a.size(); i += 3) distinct += std::memcmp(&a[i], &a[i - 3], 3) != 0;
  CHECK(distinct > w * h / 10);
  // 25 steps toward +x: the hand moves about 10 cm, and so do its pixels
  double act[4] = {1, 0, 0, -1};
  env::StepInfo info;
  const double x0 = e->sim().hand_pos()[0];
  for (int s = 0; s < 25; ++s) e->step(act, obs, &info);
  REQUIRE(e->sim().hand_pos()[0] - x0 > 0.05);
  corner.render(e->sim().d, "", moved.data());
  const long changed = differing(a, moved);
  CHECK(changed > 100);
  CHECK(changed < (long)a.size() / 2);  // the hand moved, not the whole scene

  // the caption: pixels of the top-left box change, those far from it do not
  render::SceneRenderer big(m, 320, 240, "corner", render::GeomGroups::ours, "reach.xml");
  std::vector<uint8_t> plain((size_t)320 * 240 * 3), captioned(plain.size());
  big.render(e->sim().d, "", plain.data());
  big.render(e->sim().d, render::caption_text("reach", 0, 1, 25, 1.5, -1), captioned.data());
  long in_box = 0, outside = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x)
      for (int k = 0; k < 3; ++k) {
        const size_t i = ((size_t)y * 320 + x) * 3 + k;
        if (plain[i] == captioned[i]) continue;
        if (y < 60 && x < 200) ++in_box;
        if (y >= 120) ++outside;
      }
  CHECK(in_box > 200);
  CHECK(outside == 0);
}

TEST_CASE("SceneRenderer: an unknown camera names the scene's cameras") {
  if (!gl_or_skip()) return;
  double obs[39];
  auto e = make_env("push", obs);
  try {
    render::SceneRenderer r(e->sim().m, 64, 64, "nope", render::GeomGroups::ours, "push.xml");
    FAIL("no error for an unknown camera");
  } catch (const util::Error& err) {
    const std::string msg = err.what();
    CHECK(msg.find("no camera 'nope' in push.xml") != std::string::npos);
    for (const char* c : {"corner", "topview", "behindGripper", "free"})
      CHECK(msg.find(c) != std::string::npos);
  }
}

TEST_CASE("render_rollouts: N frames of the tiled size, one tile per task") {
  if (!gl_or_skip()) return;
  env::VecEnvConfig vc;
  vc.tasks = {"reach", "push", "door-open"};
  vc.max_steps = 12;
  env::VecEnv venv(vc);
  render::RolloutOptions o;
  o.width = 48;
  o.height = 40;
  o.episodes = 2;
  o.stride = 4;
  o.camera = "topview";
  std::vector<std::vector<uint8_t>> frames;
  int fw = 0, fh = 0;
  auto sink = [&](const uint8_t* rgb, int width, int height) {
    fw = width;
    fh = height;
    frames.emplace_back(rgb, rgb + (size_t)width * height * 3);
  };
  // the scripted experts act
  auto act = [](env::VecEnv& v, float* a) {
    for (int i = 0; i < v.size(); ++i) {
      double x[4];
      v.instance(i).task().expert(v.obs_double(i), x);
      for (int k = 0; k < 4; ++k) a[i * 4 + k] = (float)x[k];
    }
  };
  render::RolloutResult r =
      render::render_rollouts(venv, {"reach", "push", "door-open"}, act, o, sink);
  // 2 episodes x 12 steps, a frame every 4th: 6 frames of 3 x 1 tiles
  CHECK(r.frames == 6);
  REQUIRE(frames.size() == 6);
  CHECK(fw == 3 * 48);
  CHECK(fh == 40);
  CHECK(r.successes.size() == 3);
  // the hands move: consecutive frames differ
  for (size_t f = 1; f < 3; ++f) CHECK(differing(frames[f - 1], frames[f]) > 0);
}

//---- the subcommand ----

TEST_CASE("render: bad flags and missing files are one-line errors") {
  // where a render that should fail would write: a fresh folder of this process
  const std::string x = test_util::scratch_dir("paco_test_render", "errors") + "/x";
  check_one_line_error("render --task reach --out " + x + "/", "exactly one of --ckpt");
  check_one_line_error("render --scripted --run /tmp --out " + x + "/", "exactly one of --ckpt");
  check_one_line_error("render --scripted", "--out");
  check_one_line_error("render --scripted --out " + x + ".avi", "must end in .mp4, .gif or /");
  check_one_line_error("render --scripted --out " + x + "/ --size 12x", "--size '12x'");
  check_one_line_error("render --scripted --out " + x + "/ --size 0x100", "--size '0x100'");
  check_one_line_error("render --scripted --out " + x + "/ --size 640x480x2", "--size");
  check_one_line_error("render --scripted --out " + x + "/ --episodes 0", "--episodes");
  check_one_line_error("render --scripted --out " + x + "/ --max-steps 501", "--max-steps");
  check_one_line_error("render --scripted --out " + x + "/ --w 1,2", "--w");
  check_one_line_error("render --scripted --out " + x + "/ --bogus", "bogus");
  if (!render::available()) {
    check_one_line_error("render --scripted --out " + x + "/", "no headless OpenGL");
    return;
  }
  check_one_line_error("render --ckpt /tmp/paco_no_such.bin --out " + x + "/",
                       "/tmp/paco_no_such.bin");
  check_one_line_error("render --run /tmp/paco_no_such_run --out " + x + "/", "paco_no_such_run");
  check_one_line_error("render --scripted --task nope --out " + x + "/", "--task 'nope'");
  check_one_line_error("render --scripted --out " + x + ".mp4", "ffmpeg",
                       "PACO_FFMPEG=/nonexistent");
}

TEST_CASE("render --scripted: N PNG frames of the asked size; an unknown camera") {
  if (!render::available() || !gl_or_skip()) return;
  const std::string dir = test_util::scratch_dir("paco_test_render", "cli");
  std::string out;
  REQUIRE(run("render --scripted --task reach --max-steps 6 --episodes 2 --size 64x48 --out " +
                  dir + "/frames/",
              &out) == 0);
  INFO(out);
  CHECK(out.find("12 frames of 64x48") != std::string::npos);
  for (int f = 0; f < 13; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%06d.png", f);
    int w = 0, h = 0;
    const bool there = render::png_size(dir + name, &w, &h);
    CHECK(there == (f < 12));
    if (there) CHECK((w == 64 && h == 48));
  }
  check_one_line_error("render --scripted --task reach --camera nope --out " + dir + "/x/",
                       "no camera 'nope'");
  // MP4 through ffmpeg, where installed
  if (render::find_ffmpeg().empty()) {
    MESSAGE("skipped the MP4 check: no ffmpeg");
    return;
  }
  REQUIRE(run("render --scripted --task push --max-steps 4 --size 64x64 --out " + dir + "/a.mp4",
              &out) == 0);
  const std::string mp4 = test_util::slurp(dir + "/a.mp4");
  REQUIRE(mp4.size() > 100);
  CHECK(mp4.substr(4, 4) == "ftyp");
}

TEST_CASE("train --video-every and render --run: a trained policy's clips; --w") {
  if (!render::available() || !gl_or_skip()) return;
  if (render::find_ffmpeg().empty()) {
    MESSAGE("skipped: no ffmpeg for the clips");
    return;
  }
  const std::string dir = test_util::scratch_dir("paco_test_render", "train");
  std::string out;
  // 200 env steps, evaluations at 100 and 200, clips of every task at 200 only
  REQUIRE(run("train --profile tiny --env-steps 200 --warmup-vec-steps 5 --eval-every 100 "
              "--eval-episodes 1 --episode-length 10 --video-every 200 --run-dir " +
                  dir + "/run",
              &out) == 0);
  for (int t : env::available_tasks()) {
    const std::string name = env::kMT10Names[t];
    INFO(name);
    CHECK(test_util::slurp(dir + "/run/videos/200_" + name + ".mp4").substr(4, 4) == "ftyp");
    CHECK_FALSE(util::file_exists(dir + "/run/videos/100_" + name + ".mp4"));
  }
  // the run's policy as PNG frames (its episode length: 10 steps)
  REQUIRE(run("render --run " + dir + "/run --task reach --size 64x64 --no-caption --out " + dir +
                  "/a/",
              &out) == 0);
  CHECK(out.find("10 frames of 64x64") != std::string::npos);
  // a w of the wrong size (paco's K is 5), then one of the right size: other actions, other
  // frames from the first step's on
  check_one_line_error("render --run " + dir + "/run --w 1,2,3,4,5,6,7 --out " + dir + "/b/",
                       "K = 5");
  REQUIRE(run("render --run " + dir +
                  "/run --task reach --size 64x64 --no-caption "
                  "--w 3,-2,1,0,0.5 --out " +
                  dir + "/w/",
              &out) == 0);
  CHECK(out.find("reach (given w)") != std::string::npos);
  CHECK(test_util::slurp(dir + "/a/frame_000000.png") ==
        test_util::slurp(dir + "/w/frame_000000.png"));
  CHECK(test_util::slurp(dir + "/a/frame_000009.png") !=
        test_util::slurp(dir + "/w/frame_000009.png"));
  check_one_line_error("render --run " + dir + "/run --w 1,x --out " + dir + "/b/",
                       "'x' is not a number");
  check_one_line_error("render --run " + dir + "/run --task nope --out " + dir + "/b/",
                       "--task 'nope'");
  INFO(out);
}
