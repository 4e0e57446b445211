// Tests of the analyse and export subcommands on tiny runs through the program: the w-space files,
// the exported actor's tensors (composed weights = sum_k w phi_k), the numpy loader reproducing
// our deterministic actions (skipped without numpy), and one-line errors for bad input.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <cmath>
#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "run/safetensors.h"
#include "child_process.h"
#include "scratch.h"
#include "util/error.h"
#include "util/fs.h"

namespace {

using test_util::one_line_error;
using test_util::slurp;
int run(const std::string& args, std::string* out, bool program = true) {
  return test_util::run_cli(args, out, program);
}

// a tiny run of a preset with two evaluations and a final checkpoint
std::string tiny_run(const std::string& dir, const std::string& preset) {
  const std::string run_dir = dir + "/" + preset;
  std::string out;
  REQUIRE_MESSAGE(run("train --profile tiny --preset " + preset +
                          " --env-steps 600 --eval-every 300 --warmup-vec-steps 5 --threads 1 "
                          "--run-dir " +
                          run_dir,
                      &out) == 0,
                  out);
  return run_dir;
}

}  // namespace

TEST_CASE("analyse and export a PaCo run; the numpy loader acts as we do") {
  const std::string dir = test_util::scratch_dir("paco_test_cli_export", "paco");
  const std::string run_dir = tiny_run(dir, "paco");
  std::string out;
  // analyse: the w-space files, with both evaluations in the history
  REQUIRE_MESSAGE(run("analyse --run " + run_dir, &out) == 0, out);
  CHECK(out.find("10 tasks, K = 5, 2 snapshot(s)") != std::string::npos);
  for (const char* f : {"w.csv", "w_history.csv", "cosine.svg", "pca.svg", "pca_history.svg"})
    CHECK_MESSAGE(util::file_exists(run_dir + "/analysis/" + f), f);
  // export with recorded observations
  const std::string actor = dir + "/actor.safetensors", rec = dir + "/rec.csv";
  REQUIRE_MESSAGE(
      run("export --run " + run_dir + " --out " + actor + " --record " + rec + " --record-steps 4",
          &out) == 0,
      out);
  const app::SafetensorsFile f = app::read_safetensors(actor);
  const nlohmann::json d = nlohmann::json::parse(f.metadata.at("paco"));
  CHECK(d["tasks"].size() == 10);
  CHECK(d["layers"].size() == 3);  // tiny profile: 2 hidden layers + output
  const app::Tensor* w = f.find("w");
  REQUIRE(w != nullptr);
  CHECK(w->shape == std::vector<int64_t>{10, 5});
  // every layer: weight[t] = sum_k w[t, k] phi[k] (compositional), bias likewise
  for (size_t l = 0; l < d["layers"].size(); ++l) {
    const app::Tensor* W = f.find("actor.layer" + std::to_string(l) + ".weight");
    const app::Tensor* phi = f.find("actor.layer" + std::to_string(l) + ".phi");
    REQUIRE(W != nullptr);
    REQUIRE(phi != nullptr);
    CHECK(d["layers"][l]["kind"] == "compositional");
    const int64_t K = phi->shape[0], in = phi->shape[1], outd = phi->shape[2];
    CHECK(W->shape == std::vector<int64_t>{10, in, outd});
    double worst = 0;
    for (int t = 0; t < 10; ++t)
      for (int64_t i = 0; i < in * outd; i += 7) {
        double s = 0;
        for (int64_t k = 0; k < K; ++k)
          s += (double)w->data[t * 5 + k] * phi->data[k * in * outd + i];
        worst = std::max(worst, std::fabs(s - W->data[t * in * outd + i]));
      }
    CHECK(worst < 1e-5);
  }
  CHECK(d["layers"][2]["out"] == 8);  // mean and log-std of 4 action dims
  // the loader in run/ reproduces our deterministic actions (Debian's python3 with numpy)
  std::string py;
  if (run("/usr/bin/python3 -c 'import numpy'", &py, false) != 0) {
    MESSAGE("skipped the numpy loader check: /usr/bin/python3 has no numpy (python3-numpy)");
    return;
  }
  REQUIRE_MESSAGE(run("/usr/bin/python3 " + std::string(PACO_SOURCE_DIR) + "/run/load_actor.py " +
                          actor + " --check " + rec + " --tol 1e-5",
                      &py, false) == 0,
                  py);
  CHECK(py.find("40 rows") != std::string::npos);
}

TEST_CASE("export of MT-SAC (one shared set, task id input); analyse refuses a method without w") {
  const std::string dir = test_util::scratch_dir("paco_test_cli_export", "mt_sac");
  const std::string run_dir = tiny_run(dir, "mt-sac");
  std::string out;
  const std::string actor = dir + "/actor.safetensors";
  REQUIRE_MESSAGE(run("export --run " + run_dir + " --out " + actor, &out) == 0, out);
  const app::SafetensorsFile f = app::read_safetensors(actor);
  const nlohmann::json d = nlohmann::json::parse(f.metadata.at("paco"));
  CHECK(d["append_task_id"] == true);
  CHECK(d["layers"][0]["kind"] == "shared");
  CHECK(d["layers"][0]["in"] == 39 + 10);
  CHECK(f.find("w") == nullptr);
  CHECK(run("analyse --run " + run_dir, &out) == 2);
  CHECK(one_line_error(out));
}

TEST_CASE("analyse / export: bad flags and missing files are one-line errors") {
  const std::string dir = test_util::scratch_dir("paco_test_cli_export", "errors");
  std::string out;
  for (const std::string& args :
       {std::string("export --ckpt ") + dir + "/none.bin --out " + dir + "/a.safetensors",
        std::string("export --ckpt x.bin"), std::string("export --out a.safetensors"),
        std::string("export --ckpt x.bin --out /nonexistent-folder/a.safetensors"),
        std::string("analyse"), std::string("analyse --run ") + dir + "/none",
        std::string("analyse --eval-json ") + dir + "/none.json",
        std::string("analyse --ckpt a --run b"), std::string("analyse --bogus 1")}) {
    CHECK_MESSAGE(run(args, &out) == 2, args);
    CHECK_MESSAGE(one_line_error(out), std::string(args + " -> " + out));
  }
}

TEST_CASE("safetensors: round trip, and damaged files are refused") {
  const std::string dir = test_util::scratch_dir("paco_test_cli_export", "format");
  const std::string path = dir + "/t.safetensors";
  app::write_safetensors(path, {{"a", {2, 3}, {1, 2, 3, 4, 5, 6}}, {"b", {1}, {7}}},
                         {{"note", "x"}});
  const app::SafetensorsFile f = app::read_safetensors(path);
  REQUIRE(f.tensors.size() == 2);
  CHECK(f.find("a")->data == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(f.find("b")->shape == std::vector<int64_t>{1});
  CHECK(f.metadata.at("note") == "x");
  CHECK_THROWS_AS(app::write_safetensors(path, {{"a", {2, 2}, {1, 2, 3}}}, {}), util::Error);
  // truncate the data: refused
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  util::write_file_atomic(path, bytes.data(), bytes.size() - 4);
  CHECK_THROWS_AS(app::read_safetensors(path), util::Error);
  util::write_file_atomic(path, bytes.data(), 5);
  CHECK_THROWS_AS(app::read_safetensors(path), util::Error);
}
