// Tests of benchmark selection (src/env/benchmark.h), the fifty-task sampling table and the
// MT50(seed=0) / MT1(task, seed=0) vectors (src/env/task_vectors.h), and the text helpers they use
// (src/util/text.h).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "env/benchmark.h"
#include "env/registry.h"
#include "env/task_vectors.h"
#include "env/vec_env.h"
#include "util/error.h"
#include "util/text.h"

namespace {

const std::string kSpec = std::string(PACO_SOURCE_DIR) + "/../shared/spec";

// the whole file ("" when absent)
std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// the message of the util::Error that fn throws ("" if none)
template <typename Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const util::Error& e) {
    return e.what();
  }
  return "";
}

// the error of parsing a benchmark text: one line, non-empty
std::string parse_error(const std::string& text) {
  std::string msg = error_of([&] { env::Benchmark::parse(text); });
  CAPTURE(text);
  CHECK(!msg.empty());
  CHECK(msg.find('\n') == std::string::npos);
  return msg;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// rows t0..t0+count of a (tasks x 50, 6) table
std::vector<double> task_rows(const std::vector<double>& v, int t0, int count = 1) {
  return std::vector<double>(v.begin() + (size_t)t0 * 50 * 6,
                             v.begin() + (size_t)(t0 + count) * 50 * 6);
}

}  // namespace

//---- text helpers ----

TEST_CASE("edit distance and near-name suggestions") {
  CHECK(util::edit_distance("", "") == 0);
  CHECK(util::edit_distance("reach", "reach") == 0);
  CHECK(util::edit_distance("reahc", "reach") == 2);
  CHECK(util::edit_distance("push", "push-wall") == 5);
  CHECK(util::edit_distance("kitten", "sitting") == 3);
  const std::vector<std::string> names = {"reach", "push", "push-wall", "pick-place", "soccer"};
  CHECK(util::did_you_mean("reahc", names) == " (did you mean: reach?)");
  // a shared part counts as near: closest first
  CHECK(util::did_you_mean("push-wal", names) == " (did you mean: push-wall, push?)");
  CHECK(util::did_you_mean("pushh", names) == " (did you mean: push?)");
  CHECK(util::did_you_mean("zzzzzzzzzz", names) == "");
}

TEST_CASE("repr_double writes doubles as Python's repr") {
  CHECK(util::repr_double(0.0) == "0.0");
  CHECK(util::repr_double(-0.0) == "-0.0");
  CHECK(util::repr_double(0.6000000238418579) == "0.6000000238418579");
  CHECK(util::repr_double(-0.1) == "-0.1");
  CHECK(util::repr_double(1.0) == "1.0");
  CHECK(util::repr_double(123.5) == "123.5");
  CHECK(util::repr_double(0.0001) == "0.0001");
  CHECK(util::repr_double(8.400041699966213e-05) == "8.400041699966213e-05");
  CHECK(util::repr_double(-4.4706996370636105e-05) == "-4.4706996370636105e-05");
  CHECK(util::repr_double(1e-05) == "1e-05");
  CHECK(util::repr_double(1e16) == "1e+16");
  CHECK(util::repr_double(1e15) == "1000000000000000.0");
  CHECK(util::repr_double(1.5e300) == "1.5e+300");
}

//---- sampling table ----

TEST_CASE("sampling table: fifty rows in the registry's MT50 order, MT10 rows are copies") {
  for (int i = 0; i < env::kMT50Count; ++i) {
    CAPTURE(i);
    CHECK(std::string(env::kMT50Sampling[i].name) == env::mt50_name(i));
    CHECK(env::sampling_spec(env::mt50_name(i)) == &env::kMT50Sampling[i]);
    const int d = env::kMT50Sampling[i].vec_dim;
    CHECK((d == 3 || d == 6));
    for (int k = d; k < 6; ++k) CHECK(env::kMT50Sampling[i].low[k] == 0.f);
  }
  CHECK(env::sampling_spec("sweep-into-v2") == &env::kMT50Sampling[46]);
  CHECK(env::sampling_spec("nope") == nullptr);
  for (int t = 0; t < env::kMT10Count; ++t) {
    const env::SamplingSpec* row = env::sampling_spec(env::kMT10Names[t]);
    REQUIRE(row != nullptr);
    CHECK(std::memcmp(row, &env::kMT10Sampling[t], sizeof(env::SamplingSpec)) == 0);
  }
  // spot checks of mt50_task_vectors.md §4: float32 bounds, the reversed range, the fixed point
  CHECK((double)env::kMT50Sampling[1].high[4] == 0.9000000953674316);
  CHECK((double)env::kMT50Sampling[0].low[1] == 0.6000000238418579);
  CHECK(env::kMT50Sampling[12].low[0] > env::kMT50Sampling[12].high[0]);
  REQUIRE(env::kMT50Sampling[46].reject_point != nullptr);
  CHECK(env::kMT50Sampling[46].reject_point[1] == 0.84);
  CHECK(env::kMT50Sampling[3].reject_min_xy == 0.25);
}

TEST_CASE("each implemented task's TaskSpec agrees with its sampling row") {
  for (int i = 0; i < env::kMT50Count; ++i) {
    if (!env::mt50_task_available(i)) continue;
    auto task = env::make_task(env::mt50_name(i));
    const env::TaskSpec& s = task->spec();
    const env::SamplingSpec& row = env::kMT50Sampling[i];
    CAPTURE(row.name);
    CHECK(s.vec_dim == row.vec_dim);
    // the v[3:5] rule (sweep-into compares with a fixed point the TaskSpec cannot hold)
    if (!row.reject_point) CHECK(s.reject_min_xy == row.reject_min_xy);
    for (int k = 0; k < s.vec_dim; ++k) {
      CHECK(s.vec_low[k] == row.low[k]);
      CHECK(s.vec_high[k] == row.high[k]);
    }
  }
}

//---- MT50 / MT1 vectors ----

TEST_CASE("MT50(seed=0) vectors: the spec's spot checks") {
  const std::vector<double> v = env::mt50_task_vectors(0);
  REQUIRE(v.size() == (size_t)50 * 50 * 6);
  auto row = [&](int task, int g) { return &v[((size_t)task * 50 + g) * 6]; };
  // assembly #0 from numpy's first six seed-0 doubles (mt50_task_vectors.md §6)
  CHECK(row(0, 0)[0] == 0.0);
  CHECK(row(0, 0)[1] == 0.6000000238418579);
  CHECK(row(0, 0)[3] == 0.008976636733141682);
  CHECK(row(0, 0)[4] == 0.792365490034608);
  CHECK(row(12, 0)[0] == 0.07706361117939382);    // disassemble's reversed range
  CHECK(row(31, 0)[0] == 0.08655419883051407);    // MT50's reach starts at output 16500
  CHECK(row(46, 0)[0] == -0.026805129893357857);  // sweep-into (fixed-point rule)
  CHECK(row(42, 49)[2] == 8.400041699966213e-05);
  CHECK(row(49, 49)[1] == 0.7612930161467719);  // the last row
  CHECK(row(49, 49)[3] == 0.0);
}

TEST_CASE("MT50(seed=0) vectors equal the spec's CSV, all 2500 rows") {
  const std::string path = kSpec + "/mt50_seed0_task_vectors.csv";
  std::ifstream f(path);
  if (!f.good()) {
    MESSAGE("skipped: " << path << " is absent");
    return;
  }
  const std::vector<double> v = env::mt50_task_vectors(0);
  std::string line;
  std::getline(f, line);
  CHECK(line == "env,index,v0,v1,v2,v3,v4,v5");
  int rows = 0, mismatches = 0, order_errors = 0;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string name, cell;
    std::getline(ss, name, ',');
    std::getline(ss, cell, ',');
    const int idx = std::stoi(cell), t = env::mt50_index(name);
    REQUIRE(t >= 0);
    // the rows come in MT50 order, 50 per env
    if (t != rows / 50 || idx != rows % 50) ++order_errors;
    const int dim = env::kMT50Sampling[t].vec_dim;
    for (int k = 0; k < 6; ++k) {
      const bool has = (bool)std::getline(ss, cell, ',') && !cell.empty();
      CHECK(has == (k < dim));
      if (has && v[((size_t)t * 50 + idx) * 6 + k] != std::strtod(cell.c_str(), nullptr))
        ++mismatches;
    }
    ++rows;
  }
  CHECK(rows == 2500);
  CHECK(order_errors == 0);
  CHECK(mismatches == 0);
}

TEST_CASE("MT1(task, seed=0): one env's stream from seed 0") {
  // MT10's reach and MT50's assembly start at output 0 of their benchmark's stream
  CHECK(env::mt1_task_vectors("reach", 0) == task_rows(env::mt10_task_vectors(0), 0));
  CHECK(env::mt1_task_vectors("assembly-v2", 0) == task_rows(env::mt50_task_vectors(0), 0));
  // elsewhere the stream differs: MT1(push) is not MT10's push, MT1(reach) not MT50's reach
  CHECK(env::mt1_task_vectors("push", 0) != task_rows(env::mt10_task_vectors(0), 1));
  CHECK(env::mt1_task_vectors("reach", 0) != task_rows(env::mt50_task_vectors(0), 31));
  // the redraw rule applies: pick-place's puck and goal stay 0.15 apart
  const std::vector<double> pp = env::mt1_task_vectors("pick-place", 0);
  REQUIRE(pp.size() == 300u);
  for (int g = 0; g < 50; ++g) {
    const double* r = &pp[(size_t)g * 6];
    CHECK(std::hypot(r[0] - r[3], r[1] - r[4]) >= 0.15);
  }
  CHECK_THROWS_AS(env::mt1_task_vectors("nope", 0), util::Error);
}

TEST_CASE("fresh draws obey each row's rule, sweep-into's fixed point included") {
  util::Rng rng = util::Rng::stream(5, "fresh");
  const env::SamplingSpec& sweep = *env::sampling_spec("sweep-into");
  const env::SamplingSpec& box = *env::sampling_spec("box-close");
  for (int i = 0; i < 300; ++i) {
    double v[6], w[6];
    env::fresh_task_vector(sweep, rng, v);
    CHECK(std::hypot(v[0] - 0.0, v[1] - 0.84) >= 0.15);
    env::fresh_task_vector(box, rng, w);
    CHECK(std::hypot(w[0] - w[3], w[1] - w[4]) >= 0.25);
    for (int k = 0; k < 6; ++k) {
      CHECK(w[k] >= (double)box.low[k]);
      CHECK(w[k] <= (double)box.high[k]);
    }
  }
}

//---- benchmark selection ----

TEST_CASE("benchmark mt10 (the default) is exactly the previous task list and vectors") {
  const env::Benchmark def;
  const env::Benchmark parsed = env::Benchmark::parse(" MT10 ");
  CHECK(def == parsed);
  CHECK(def.text() == "mt10");
  CHECK(def.goals() == env::Benchmark::Goals::mt10);
  CHECK(def.goals_text() == "MT10(seed=0)");
  const std::vector<std::string> want = {
      "reach",       "push",         "pick-place",           "door-open",
      "drawer-open", "drawer-close", "button-press-topdown", "peg-insert-side",
      "window-open", "window-close"};
  CHECK(def.tasks() == want);
  for (int t = 0; t < env::kMT10Count; ++t) CHECK(def.index(env::kMT10Names[t]) == t);
  CHECK(def.index("pick-place-v2") == 2);
  CHECK(def.index("assembly") == -1);
  CHECK(def.task_vectors() == env::mt10_task_vectors(0));
  CHECK(def.unavailable().empty());
}

TEST_CASE("benchmark mt50, mt1:<task> and a comma list") {
  const env::Benchmark mt50 = env::Benchmark::parse("mt50");
  REQUIRE(mt50.size() == 50);
  for (int i = 0; i < 50; ++i) CHECK(mt50.tasks()[i] == env::mt50_name(i));
  CHECK(mt50.task_vectors() == env::mt50_task_vectors(0));
  CHECK(mt50.goals_text() == "MT50(seed=0)");

  const env::Benchmark one = env::Benchmark::parse("mt1:Push-V2");
  CHECK(one.text() == "mt1:push");
  CHECK(one.tasks() == std::vector<std::string>{"push"});
  CHECK(one.goals() == env::Benchmark::Goals::mt1);
  CHECK(one.goals_text() == "MT1(push, seed=0)");
  CHECK(one.task_vectors() == env::mt1_task_vectors("push", 0));
  CHECK(env::Benchmark::parse(one.text()) == one);

  // the paper's 3-task study: the given order, each task's MT50(seed=0) rows
  const env::Benchmark three = env::Benchmark::parse("reach, push ,peg-insert-side-v2");
  CHECK(three.text() == "reach,push,peg-insert-side");
  CHECK(three.index("peg-insert-side") == 2);
  const std::vector<double> all = env::mt50_task_vectors(0), mine = three.task_vectors();
  CHECK(task_rows(mine, 0) == task_rows(all, 31));
  CHECK(task_rows(mine, 1) == task_rows(all, 33));
  CHECK(task_rows(mine, 2) == task_rows(all, 28));
  CHECK(env::Benchmark::parse(three.text()) == three);
  // a list of one task takes MT50's rows too, unlike mt1:<task>
  const env::Benchmark single = env::Benchmark::parse("push");
  CHECK(single.task_vectors() == task_rows(all, 33));
  CHECK(single != one);
  // the ten MT10 names as a list are not mt10: other goals
  std::string ten;
  for (int t = 0; t < env::kMT10Count; ++t) ten += std::string(t ? "," : "") + env::kMT10Names[t];
  const env::Benchmark list10 = env::Benchmark::parse(ten);
  CHECK(list10.tasks() == env::Benchmark().tasks());
  CHECK(list10 != env::Benchmark());
  CHECK(list10.task_vectors() != env::mt10_task_vectors(0));
}

TEST_CASE("benchmark: bad texts are one-line errors that suggest near names") {
  CHECK(contains(parse_error(""), "mt1:<task>"));
  CHECK(contains(parse_error("reahc"), "did you mean: reach"));
  CHECK(contains(parse_error("mt5"), "mt50"));
  CHECK(contains(parse_error("mt1"), "mt1:reach"));
  CHECK(contains(parse_error("mt1:pick-plase"), "pick-place"));
  CHECK(contains(parse_error("mt1:"), "empty task name"));
  std::string twice = parse_error("reach,push,reach");
  CHECK(contains(twice, "'reach' is listed twice (items 1 and 3)"));
  CHECK(contains(twice, "reach-wall"));
  CHECK(contains(parse_error("push,,reach"), "empty task name"));
  CHECK(contains(parse_error("push,door-opn"), "door-open"));
  CHECK(contains(parse_error("push,mt10"), "unknown task 'mt10'"));
}

TEST_CASE("task_vectors_csv of mt50 equals the spec's CSV byte for byte") {
  const std::string path = kSpec + "/mt50_seed0_task_vectors.csv";
  const std::string want = slurp(path);
  if (want.empty()) {
    MESSAGE("skipped: " << path << " is absent");
    return;
  }
  const std::string got = env::task_vectors_csv(env::Benchmark::parse("mt50"));
  CHECK(got.size() == want.size());
  CHECK(got == want);
  // and MT10's companion file
  const std::string want10 = slurp(kSpec + "/mt10_seed0_task_vectors.csv");
  if (!want10.empty()) CHECK(env::task_vectors_csv(env::Benchmark()) == want10);
}

//---- VecEnv on a benchmark ----

TEST_CASE("VecEnv on a benchmark: task_index is the list position, goals are the list's") {
  env::VecEnvConfig cfg;
  cfg.benchmark = env::Benchmark::parse("push,reach");
  cfg.variation = env::Variation::mt10_fixed;
  env::VecEnv venv(cfg);
  REQUIRE(venv.size() == 2);
  CHECK(venv.task_index()[0] == 0);
  CHECK(venv.task_index()[1] == 1);
  CHECK(venv.task_name(0) == "push");
  CHECK(venv.task_name(1) == "reach");
  // each instance's vector is one of its task's 50 MT50(seed=0) rows
  const std::vector<double> all = env::mt50_task_vectors(0);
  const int mt50_of[2] = {33, 31};
  for (int i = 0; i < 2; ++i) {
    bool found = false;
    for (int g = 0; g < 50; ++g)
      found = found || std::memcmp(venv.task_vector(i), &all[((size_t)mt50_of[i] * 50 + g) * 6],
                                   6 * sizeof(double)) == 0;
    CHECK(found);
  }
  // copies of a listed task; a task outside the list is an error naming the benchmark
  cfg.tasks = {"reach", "reach", "push"};
  env::VecEnv copies(cfg);
  CHECK(copies.task_index()[0] == 1);
  CHECK(copies.task_index()[2] == 0);
  cfg.tasks = {"pick-place"};
  CHECK(contains(error_of([&] { env::VecEnv bad(cfg); }), "not in the benchmark 'push,reach'"));
}

TEST_CASE("VecEnv mt1: every reset draws from MT1(task, seed=0)") {
  env::VecEnvConfig cfg;
  cfg.benchmark = env::Benchmark::parse("mt1:reach");
  cfg.max_steps = 2;
  env::VecEnv venv(cfg);
  REQUIRE(venv.size() == 1);
  const std::vector<double> mt1 = env::mt1_task_vectors("reach", 0);
  std::vector<float> act(4, 0.f);
  for (int ep = 0; ep < 5; ++ep) {
    bool found = false;
    for (int g = 0; g < 50; ++g)
      found =
          found || std::memcmp(venv.task_vector(0), &mt1[(size_t)g * 6], 6 * sizeof(double)) == 0;
    CHECK(found);
    venv.step(act.data());
    venv.step(act.data());
  }
}
