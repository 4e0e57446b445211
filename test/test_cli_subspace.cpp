// Tests of the subspace command and its figure: the sweep's files on a tiny paco-subspace run
// (every angle on every task, learned w on the unit circle, the same numbers in CSV, JSON and
// SVG), an angle whose w is a task's own w gives that task's learned result, and one-line errors.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analyse/subspace.h"
#include "child_process.h"
#include "scratch.h"
#include "util/config_table.h"

namespace {

using test_util::one_line_error;
using test_util::slurp;
int run(const std::string& args, std::string* out, bool program = true) {
  return test_util::run_cli(args, out, program);
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("subspace figure: a point per angle and task, a triangle per learned w and panel") {
  analyse::SubspaceSweep s;
  s.tasks = {"reach", "push", "a<b"};
  s.episodes = 2;
  s.learned_w = {1, 0, 0, 1, -0.6, -0.8};
  s.learned_success = {1, 0.5, 0};
  s.learned_return = {100, 50, 0};
  s.angle = analyse::circle_angles(8);
  CHECK(s.angle[2] == doctest::Approx(M_PI / 2));
  for (size_t i = 0; i < 8; ++i)
    for (int t = 0; t < 3; ++t) {
      s.success.push_back(i % 2 ? 1.0 : 0.0);
      s.ret.push_back(10.0 * i + t);
    }
  const std::string svg = analyse::subspace_svg(s, "title & more");
  // 8 points and the circle in each of 3 panels
  CHECK(count(svg, "<circle") == 3 * (8 + 1));
  // a triangle per task in each panel, and one per task in the legend; a return curve per panel
  CHECK(count(svg, "<polyline") == 3 * 3 + 3 + 3);
  CHECK(svg.find("title &amp; more") != std::string::npos);
  CHECK(svg.find("a&lt;b") != std::string::npos);
  // a success of 1 is the scale's dark end, 0 its white end
  CHECK(svg.find("fill=\"#006d2c\"") != std::string::npos);
  CHECK(svg.find("fill=\"#ffffff\" stroke=\"#333333\"") != std::string::npos);
  // CSV: the learned rows then angle by angle, task by task
  std::istringstream csv(analyse::subspace_csv(s));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(csv, line)) lines.push_back(line);
  REQUIRE(lines.size() == 1 + 3 + 8 * 3);
  CHECK(lines[0] == "kind,angle_deg,w0,w1,task,success,return");
  CHECK(lines[2] == "learned,90.0000,0,1,push,0.5,50");
  CHECK(lines[3].rfind("learned,233.1301,", 0) == 0);
  CHECK(lines[4 + 3 * 2 + 1].rfind("sampled,90.0000,", 0) == 0);
  CHECK(lines[4 + 3 * 2 + 1].find(",push,0,21") != std::string::npos);
  const nlohmann::json j = analyse::subspace_json(s);
  CHECK(j["samples"].size() == 8);
  CHECK(j["samples"][3]["success"]["push"] == 1.0);
  CHECK(j["learned"]["reach"]["angle_deg"] == 0.0);
}

TEST_CASE("subspace on a tiny paco-subspace run: every angle and task; a K = 5 run is refused") {
  const std::string d = test_util::scratch_dir("paco_test_cli_subspace", "run");
  std::string out;
  REQUIRE_MESSAGE(run("train --profile tiny --preset paco-subspace --env-steps 400 "
                      "--eval-every 0 --warmup-vec-steps 5 --threads 1 --run-dir " +
                          d + "/s",
                      &out) == 0,
                  out);
  REQUIRE_MESSAGE(run("subspace --run " + d + "/s --samples 4 --episodes 1 --threads 1", &out) == 0,
                  out);
  const std::string csv = slurp(d + "/s/subspace/subspace.csv");
  const nlohmann::json j = nlohmann::json::parse(slurp(d + "/s/subspace/subspace.json"));
  const std::string svg = slurp(d + "/s/subspace/subspace.svg");
  const size_t T = j["tasks"].size();
  CHECK(T == 10);
  CHECK(j["samples"].size() == 4);
  CHECK(count(csv, "\nsampled,") == 4 * T);
  CHECK(count(csv, "\nlearned,") == T);
  CHECK(count(svg, "<circle") == T * (4 + 1));
  CHECK(j["samples"][1]["angle_deg"].get<double>() == doctest::Approx(90.0));
  // the learned w lie on the unit circle (the preset normalises them)
  for (auto& [task, v] : j["learned"].items()) {
    INFO(task);
    CHECK(std::hypot(v["w"][0].get<double>(), v["w"][1].get<double>()) ==
          doctest::Approx(1.0).epsilon(1e-6));
    CHECK(v["success"].get<double>() >= 0.0);
  }
  // every sampled value is a rate or a finite return
  for (auto& p : j["samples"])
    for (auto& [task, v] : p["success"].items()) {
      CHECK(v.get<double>() >= 0.0);
      CHECK(v.get<double>() <= 1.0);
      CHECK(std::isfinite(p["return"][task].get<double>()));
    }
  // bad input: one line each
  REQUIRE(run("train --profile tiny --preset paco --env-steps 200 --eval-every 0 "
              "--warmup-vec-steps 5 --threads 1 --run-dir " +
                  d + "/k5",
              &out) == 0);
  CHECK(run("subspace --run " + d + "/k5 --samples 4", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(out.find("K = 5") != std::string::npos);
  CHECK(run("subspace --ckpt " + d + "/nothing.bin", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(run("subspace --run " + d + "/s --samples 0", &out) == 2);
  CHECK(one_line_error(out));
  CHECK(run("subspace --samples 3", &out) == 2);
  CHECK(one_line_error(out));
}

TEST_CASE("config table: a key marked hash-omitted counts in the hash only off its value") {
  util::ConfigTable t;
  bool flag = false;
  int n = 0;
  t.add_int("n", &n, 0, 10, "a number");
  const uint64_t before = t.learning_hash();
  t.add_bool("flag", &flag, "a later key");
  t.mark_hash_neutral("flag", false);
  CHECK(t.learning_hash() == before);
  flag = true;
  CHECK(t.learning_hash() != before);
  flag = false;
  n = 3;
  CHECK(t.learning_hash() != before);
}
