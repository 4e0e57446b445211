// Tests of transfer on a frozen Phi through the program, on tiny runs: a PaCo source on three
// tasks, then a fourth task learned with --grow: the source's sets are bit-identical in every
// net of the transfer run (and the source file is untouched), the new set and w learn, the merged
// checkpoint's old tasks act and evaluate exactly as the source, a stopped and resumed transfer
// ends bit-identical to an uninterrupted one, and bad input is one line.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nn/mlp.h"
#include "paco/agent.h"
#include "run/checkpoint.h"
#include "child_process.h"
#include "scratch.h"
#include "train/from_checkpoint.h"
#include "train/transfer.h"
#include "util/rng.h"

namespace {

using test_util::one_line_error;
using test_util::slurp;
int run(const std::string& args, std::string* out, bool program = true) {
  return test_util::run_cli(args, out, program);
}

// set k of layer l of a net: its (in, out) weights then its (out) bias
std::vector<float> set_of(const nn::Mlp& net, int l, int k) {
  const nn::CompLinearShape& s = net.layer_shape(l);
  const size_t E = (size_t)s.in * s.out;
  std::vector<float> v(net.layer_phi(l) + k * E, net.layer_phi(l) + (k + 1) * E);
  v.insert(v.end(), net.layer_phib(l) + k * s.out, net.layer_phib(l) + (k + 1) * s.out);
  return v;
}

std::vector<nn::Mlp*> nets(paco::Agent& a) {
  return {&a.actor(), &a.critic(0), &a.critic(1), &a.target(0), &a.target(1)};
}

const char* kTiny = " --eval-every 0 --warmup-vec-steps 5 --threads 1 ";

}  // namespace

TEST_CASE("transfer: a new task's w on the frozen sets; old tasks unchanged; resume; errors") {
  // the benchmark key (train --benchmark) is what names the source's tasks and the new one
  if (!app::make_setup("mt10", "paco", "tiny")->table.find("benchmark")) {
    MESSAGE("skipped: this build has no benchmark key (train --benchmark)");
    return;
  }
  const std::string d = test_util::scratch_dir("paco_test_cli_transfer", "t");
  std::string out;
  // the source: PaCo with K = 3 on three tasks
  REQUIRE_MESSAGE(
      run("train --profile tiny --preset paco-k3 --benchmark reach,door-open,drawer-open"
          " --env-steps 600" +
              std::string(kTiny) + "--run-dir " + d + "/src",
          &out) == 0,
      out);
  const std::string src = app::read_latest(d + "/src/ckpt");
  REQUIRE(!src.empty());
  const std::string src_hash = app::file_hash(src);
  // the transfer: drawer-close on the frozen sets plus one new set
  const std::string tr =
      "transfer --from " + src + " --task drawer-close --grow 4 --env-steps 300" + kTiny;
  REQUIRE_MESSAGE(run(tr + "--run-dir " + d + "/x --dump-params " + d + "/x.bin", &out) == 0, out);
  CHECK(out.find("merged.ckpt") != std::string::npos);
  CHECK(app::file_hash(src) == src_hash);  // the source file is untouched
  const nlohmann::json cfg = nlohmann::json::parse(slurp(d + "/x/config.json"));
  CHECK(cfg["benchmark"] == "drawer-close");
  CHECK(cfg["sac.K"] == 4);
  CHECK(cfg["sac.frozen_sets"] == 3);
  CHECK(cfg["sac.learn_w"] == false);
  CHECK(cfg["transfer.from_hash"] == src_hash);
  CHECK(cfg["transfer.from"].get<std::string>().front() == '/');

  // the transfer's start (the source's sets copied in, w_T on the new set alone: a fresh net)
  // and its end (the source's three sets bit for bit; the fourth set learned, w_T fixed)
  app::RestoredLearner s = app::restore_learner(src);
  app::RestoredLearner x = app::restore_learner(app::read_latest(d + "/x/ckpt"));
  auto fresh = x.setup->backend->make_learner(x.setup->train);
  app::init_transfer_learner(*fresh, *x.setup);
  paco::Agent& sa = *s.learner->mutable_paco_agent();
  paco::Agent& xa = *x.learner->mutable_paco_agent();
  paco::Agent& fa = *fresh->mutable_paco_agent();
  REQUIRE(xa.num_tasks() == 1);
  REQUIRE(xa.w_cols() == 4);
  CHECK(std::vector<float>(fa.w_actor(), fa.w_actor() + 4) == std::vector<float>{0, 0, 0, 1});
  const auto sn = nets(sa), xn = nets(xa), fn = nets(fa);
  for (int i = 0; i < 5; ++i)
    for (int l = 0; l < sn[i]->num_layers(); ++l) {
      INFO("net " << i << " layer " << l);
      for (int k = 0; k < 3; ++k) {
        CHECK(set_of(*fn[i], l, k) == set_of(*sn[i], l, k));
        CHECK(set_of(*xn[i], l, k) == set_of(*sn[i], l, k));
      }
      CHECK(set_of(*xn[i], l, 3) != set_of(*fn[i], l, 3));
    }
  CHECK(std::vector<float>(xa.w_actor(), xa.w_actor() + 4) == std::vector<float>{0, 0, 0, 1});
  // w_T fixed on the new set: the new task trains as a fresh single-task SAC does (the same
  // initial weights, the same updates, up to the kernels' float rounding: at the small profile
  // the two runs' evaluations came out byte-identical), so after 300 env steps they act alike
  REQUIRE_MESSAGE(run("train --profile tiny --preset single-task-sac --benchmark drawer-close "
                      "--env-steps 300" +
                          std::string(kTiny) + "--run-dir " + d + "/st",
                      &out) == 0,
                  out);
  {
    app::RestoredLearner st = app::restore_learner(app::read_latest(d + "/st/ckpt"));
    std::vector<float> obs(4 * 39), act_x(4 * 4), act_st(4 * 4);
    util::Rng r = util::Rng::stream(3, "obs");
    for (auto& v : obs) v = (float)r.uniform(-0.5, 0.5);
    const int32_t task[4] = {0, 0, 0, 0};
    x.learner->act(obs.data(), task, 4, true, act_x.data());
    st.learner->act(obs.data(), task, 4, true, act_st.data());
    float gap = 0.f;
    for (size_t i = 0; i < act_x.size(); ++i) gap = std::max(gap, std::fabs(act_x[i] - act_st[i]));
    INFO("largest action gap " << gap);
    CHECK(gap < 1e-5f);  // 1e-8 measured; a wrong init or w gives O(0.1)
  }
  // with --set sac.learn_w=true w_T learns from there; the source's sets still stay as they were
  REQUIRE_MESSAGE(run(tr + "--set sac.learn_w=true --run-dir " + d + "/lw", &out) == 0, out);
  {
    app::RestoredLearner lw = app::restore_learner(app::read_latest(d + "/lw/ckpt"));
    paco::Agent& la = *lw.learner->mutable_paco_agent();
    CHECK(std::vector<float>(la.w_actor(), la.w_actor() + 4) != std::vector<float>{0, 0, 0, 1});
    const auto ln = nets(la);
    for (int i = 0; i < 5; ++i)
      for (int l = 0; l < sn[i]->num_layers(); ++l)
        for (int k = 0; k < 3; ++k) CHECK(set_of(*ln[i], l, k) == set_of(*sn[i], l, k));
  }

  // the merged checkpoint: the old tasks' w padded with zeros, their actions and evaluation the
  // source's exactly
  const std::string merged = d + "/x/merged.ckpt";
  app::RestoredLearner m = app::restore_learner(merged);
  paco::Agent& ma = *m.learner->mutable_paco_agent();
  REQUIRE(ma.num_tasks() == 4);
  REQUIRE(ma.w_cols() == 4);
  for (int t = 0; t < 3; ++t) {
    CHECK(std::vector<float>(ma.w_actor() + 4 * t, ma.w_actor() + 4 * t + 3) ==
          std::vector<float>(sa.w_actor() + 3 * t, sa.w_actor() + 3 * t + 3));
    CHECK(ma.w_actor()[4 * t + 3] == 0.f);
  }
  CHECK(std::vector<float>(ma.w_actor() + 12, ma.w_actor() + 16) ==
        std::vector<float>(xa.w_actor(), xa.w_actor() + 4));
  {
    std::vector<float> obs(3 * 39), act_s(3 * 4), act_m(3 * 4);
    util::Rng r = util::Rng::stream(2, "obs");
    for (auto& v : obs) v = (float)r.uniform(-0.5, 0.5);
    const int32_t task[3] = {0, 1, 2};
    s.learner->act(obs.data(), task, 3, true, act_s.data());
    m.learner->act(obs.data(), task, 3, true, act_m.data());
    CHECK(act_s == act_m);
  }
  REQUIRE(run("eval --ckpt " + src + " --episodes 2 --threads 1 --json " + d + "/es.json", &out) ==
          0);
  REQUIRE(run("eval --ckpt " + merged + " --episodes 2 --threads 1 --json " + d + "/em.json",
              &out) == 0);
  const nlohmann::json es = nlohmann::json::parse(slurp(d + "/es.json"));
  const nlohmann::json em = nlohmann::json::parse(slurp(d + "/em.json"));
  for (const char* t : {"reach", "door-open", "drawer-open"}) {
    INFO(t);
    CHECK(em["tasks"][t]["success"] == es["tasks"][t]["success"]);
    CHECK(em["tasks"][t]["return"] == es["tasks"][t]["return"]);
  }
  CHECK(em["tasks"].contains("drawer-close"));

  // stopped half-way and resumed: the same learner state as the uninterrupted run
  REQUIRE_MESSAGE(run(tr + "--run-dir " + d + "/y --stop-after 150", &out) == 0, out);
  CHECK_FALSE(util::file_exists(d + "/y/merged.ckpt"));
  REQUIRE_MESSAGE(run("transfer --resume " + d + "/y --dump-params " + d + "/y.bin", &out) == 0,
                  out);
  CHECK(util::file_exists(d + "/y/merged.ckpt"));
  const std::string px = slurp(d + "/x.bin"), py = slurp(d + "/y.bin");
  REQUIRE(px.size() > 1000);
  CHECK(px == py);

  // bad input: one line each
  CHECK(run("transfer --from " + src + " --task reach --run-dir " + d + "/e1", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(out.find("already one of the source's tasks") != std::string::npos);
  CHECK(run("transfer --from " + src + " --task drawer-close --grow 2 --run-dir " + d + "/e2",
            &out) == 2);
  CHECK(one_line_error(out));
  CHECK(run("transfer --from " + src + " --task drawer-close --set sac.learn_w=false --run-dir " +
                d + "/e3",
            &out) == 2);
  CHECK(one_line_error(out));
  CHECK(out.find("nothing but alpha") != std::string::npos);
  CHECK(run("transfer --task drawer-close", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(run("transfer --from " + d + "/none.bin --task drawer-close", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(run("transfer --resume " + d + "/src", &out) == 2);  // not a transfer run
  CHECK(one_line_error(out));
  REQUIRE(run("train --profile tiny --preset mt-sac --benchmark reach,push --env-steps 100" +
                  std::string(kTiny) + "--run-dir " + d + "/mt",
              &out) == 0);
  CHECK(run("transfer --from " + app::read_latest(d + "/mt/ckpt") + " --task drawer-close", &out) ==
        2);
  CHECK(one_line_error(out));
}
