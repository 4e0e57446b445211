// Tests of the run summaries (src/analyse/summary.*) and the statistics under them
// (src/util/stats.*): the Student-t CDF and Welch's test against values computed with mpmath
// (30 digits), exact means and sample stds of synthetic run folders, the method naming, the sweep
// layout's point.json, unfinished runs, and bad files as warnings.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "analyse/summary.h"
#include "scratch.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/stats.h"

namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// a run folder: config.json (preset, seed, env_steps and `extra` keys), eval.csv with one row per
// (env_steps, success of reach, success of push); success_mean is their mean
struct Row {
  int64_t steps;
  double reach, push;
};
std::string make_run(const std::string& root, const std::string& name, const std::string& preset,
                     int seed, int64_t env_steps, const std::vector<Row>& rows,
                     const std::string& extra = "") {
  const std::string d = root + "/" + name;
  util::make_dirs(d);
  write(d + "/config.json", "{\"preset\": \"" + preset + "\", \"seed\": " + std::to_string(seed) +
                                ", \"env_steps\": " + std::to_string(env_steps) +
                                ", \"stop_after\": 0, \"threads\": " + std::to_string(seed) +
                                ", \"build\": {\"seed\": 1}" + extra + "}");
  std::string csv =
      "env_steps,updates,episodes_per_task,success_mean,return_mean,success_reach,success_push,"
      "return_reach,return_push\n";
  for (const Row& r : rows)
    csv += std::to_string(r.steps) + ",0,10," + std::to_string(0.5 * (r.reach + r.push)) + ",1," +
           std::to_string(r.reach) + "," + std::to_string(r.push) + ",1,1\n";
  write(d + "/eval.csv", csv);
  return d;
}

// the run-control keys the command passes (here: the ones the synthetic configs vary)
analyse::SummaryOptions options() {
  analyse::SummaryOptions o;
  o.ignore = {"threads", "env_steps", "stop_after"};
  return o;
}

const analyse::MethodSummary& method(const analyse::Summary& s, const std::string& name) {
  for (const auto& m : s.methods)
    if (m.name == name) return m;
  FAIL("no method " << name);
  return s.methods[0];
}

bool has_warning(const analyse::Summary& s, const std::string& part) {
  for (const auto& w : s.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

// three paco seeds (finals 0.5, 0.6, 0.8) and three mt-sac seeds, the third unfinished
std::string two_methods(const std::string& name) {
  const std::string root = test_util::scratch_dir("paco_summary", name);
  make_run(root, "paco-s1", "paco", 1, 200, {{100, 0.2, 0.2}, {200, 0.4, 0.6}});
  make_run(root, "paco-s2", "paco", 2, 200, {{100, 0.2, 0.4}, {200, 0.6, 0.6}});
  make_run(root, "paco-s3", "paco", 3, 200, {{100, 0.4, 0.4}, {200, 0.8, 0.8}});
  make_run(root, "mt-sac-s1", "mt-sac", 1, 200, {{100, 0.0, 0.2}, {200, 0.2, 0.2}});
  make_run(root, "mt-sac-s2", "mt-sac", 2, 200, {{100, 0.2, 0.0}, {200, 0.4, 0.2}});
  make_run(root, "mt-sac-s3", "mt-sac", 3, 200, {{100, 0.4, 0.2}});
  return root;
}

}  // namespace

TEST_CASE("stats: the Student-t CDF matches mpmath and the closed forms of 1 and 2 dof") {
  // (t, dof, P(T <= t)) from mpmath's regularised incomplete beta at 30 digits
  const double cases[][3] = {{2.0, 10, 0.96330598261462982},  {-1.5, 3.7, 0.10679908460100677},
                             {0.3, 1, 0.59277357907774234},   {4.0, 2.5, 0.98049351207934088},
                             {1.0, 100, 0.84013792210793832}, {-3.0, 0.5, 0.18365407799297172},
                             {12.0, 7, 0.99999682084481091}};
  for (const auto& c : cases) {
    CAPTURE(c[0]);
    CAPTURE(c[1]);
    CHECK(util::student_t_cdf(c[0], c[1]) == doctest::Approx(c[2]).epsilon(1e-12));
  }
  // 1 dof is Cauchy, 2 dof has 1/2 + t / (2 sqrt(2 + t^2))
  for (double t : {-7.0, -1.0, 0.0, 0.25, 3.0, 40.0}) {
    CHECK(util::student_t_cdf(t, 1) == doctest::Approx(0.5 + std::atan(t) / M_PI).epsilon(1e-13));
    CHECK(util::student_t_cdf(t, 2) ==
          doctest::Approx(0.5 + t / (2 * std::sqrt(2 + t * t))).epsilon(1e-13));
  }
  // large dofs (towards the normal's 0.975 at its two-sided 5 % point: lgamma's cancellation
  // at large a costs digits, ~1e-11 at 1e6 dof) and a far tail
  CHECK(util::student_t_cdf(1.959963984540054, 1e3) ==
        doctest::Approx(0.97486129948365123).epsilon(1e-13));
  CHECK(util::student_t_cdf(1.959963984540054, 1e6) ==
        doctest::Approx(0.97499986135238917).epsilon(1e-10));
  CHECK(util::student_t_cdf(-40, 3) == doctest::Approx(1.7190340394579264e-5).epsilon(1e-11));
  CHECK(util::student_t_cdf(INFINITY, 3) == 1);
  CHECK(util::student_t_cdf(-INFINITY, 3) == 0);
  CHECK(std::isnan(util::student_t_cdf(1, 0)));
  CHECK(std::isnan(util::student_t_cdf(NAN, 4)));
  CHECK(std::isnan(util::incomplete_beta(1.5, 1, 1)));
  CHECK(util::incomplete_beta(0.3, 1, 1) == doctest::Approx(0.3).epsilon(1e-14));
}

TEST_CASE("stats: mean and sample std, Welch's t-test against precomputed values") {
  const util::MeanStd m = util::mean_std({0.5, 0.6, 0.8});
  CHECK(m.n == 3);
  CHECK(m.mean == doctest::Approx(0.63333333333333333).epsilon(1e-15));
  CHECK(m.std == doctest::Approx(0.15275252316519467).epsilon(1e-14));
  CHECK(std::isnan(util::mean_std({0.4}).std));
  CHECK(util::mean_std({0.4}).mean == 0.4);
  CHECK(std::isnan(util::mean_std({}).mean));
  // (t, dof, two-sided p) from mpmath
  util::WelchTest w = util::welch_t_test({0.2, 0.3}, {0.5, 0.6, 0.8});
  REQUIRE(w.valid);
  CHECK(w.t == doctest::Approx(-3.7811767080232176).epsilon(1e-12));
  CHECK(w.dof == doctest::Approx(2.894291754756871).epsilon(1e-12));
  CHECK(w.p == doctest::Approx(0.034492466234275458).epsilon(1e-10));
  w = util::welch_t_test({1, 2, 3, 4, 5}, {2, 4, 6, 8, 10, 12});
  CHECK(w.t == doctest::Approx(-2.3763541031440183).epsilon(1e-12));
  CHECK(w.dof == doctest::Approx(6.9722557297949337).epsilon(1e-12));
  CHECK(w.p == doctest::Approx(0.049284338206730521).epsilon(1e-10));
  // swapping the samples flips t, keeps dof and p
  const util::WelchTest back = util::welch_t_test({2, 4, 6, 8, 10, 12}, {1, 2, 3, 4, 5});
  CHECK(back.t == doctest::Approx(-w.t).epsilon(1e-14));
  CHECK(back.p == doctest::Approx(w.p).epsilon(1e-14));
  // too few values, no spread
  CHECK_FALSE(util::welch_t_test({1}, {1, 2}).valid);
  CHECK_FALSE(util::welch_t_test({1, 1}, {1, 1}).valid);
  const util::WelchTest apart = util::welch_t_test({1, 1}, {2, 2});
  CHECK(apart.valid);
  CHECK(apart.p == 0);
  CHECK(apart.t == -INFINITY);
}

TEST_CASE("summarize: exact means and stds over seeds, the final, Welch, an unfinished run") {
  const std::string root = two_methods("plain");
  const analyse::Summary s = analyse::summarize({root}, options());
  REQUIRE(s.runs.size() == 6);
  CHECK(s.naming == "config");
  REQUIRE(s.methods.size() == 2);
  // methods in the order of their first run (folders sorted by name): mt-sac, then paco
  CHECK(s.methods[0].name == "mt-sac");
  CHECK(s.methods[1].name == "paco");
  CHECK(s.reference == "paco");  // paco when present, even if not first

  const analyse::MethodSummary& p = method(s, "paco");
  CHECK(p.runs.size() == 3);
  CHECK(p.finished == 3);
  REQUIRE(p.curve.size() == 2);
  CHECK(p.curve[0].env_steps == 100);
  CHECK(p.curve[0].success.n == 3);
  // success_mean at 100: 0.2, 0.3, 0.4
  CHECK(p.curve[0].success.mean == doctest::Approx(0.3).epsilon(1e-12));
  CHECK(p.curve[0].success.std == doctest::Approx(0.1).epsilon(1e-12));
  CHECK(p.final_steps == 200);
  CHECK(p.final.mean == doctest::Approx(0.63333333333333333).epsilon(1e-12));
  CHECK(p.final.std == doctest::Approx(0.15275252316519467).epsilon(1e-12));
  // per task at the end: reach 0.4, 0.6, 0.8; push 0.6, 0.6, 0.8
  REQUIRE(p.tasks == std::vector<std::string>{"reach", "push"});
  CHECK(p.final_task[0].mean == doctest::Approx(0.6).epsilon(1e-12));
  CHECK(p.final_task[0].std == doctest::Approx(0.2).epsilon(1e-12));
  CHECK(p.final_task[1].mean == doctest::Approx(2.0 / 3).epsilon(1e-12));
  CHECK(p.curve[1].task[1].std == doctest::Approx(0.11547005383792516).epsilon(1e-12));
  CHECK_FALSE(p.welch.valid);  // the reference itself

  // mt-sac: 3 runs, the third stopped after its first evaluation
  const analyse::MethodSummary& m = method(s, "mt-sac");
  CHECK(m.runs.size() == 3);
  CHECK(m.finished == 2);
  CHECK(m.curve[0].success.n == 3);  // all three reached 100
  CHECK(m.curve[0].success.mean == doctest::Approx((0.1 + 0.1 + 0.3) / 3).epsilon(1e-12));
  CHECK(m.curve[1].success.n == 2);  // fewer seeds at 200
  CHECK(m.final.n == 2);
  CHECK(m.final.mean == doctest::Approx(0.25).epsilon(1e-12));
  CHECK(m.final.std == doctest::Approx(0.070710678118654752).epsilon(1e-12));
  REQUIRE(m.welch.valid);
  CHECK(m.welch.t == doctest::Approx(-3.7811767080232176).epsilon(1e-9));
  CHECK(m.welch.dof == doctest::Approx(2.894291754756871).epsilon(1e-9));
  CHECK(m.welch.p == doctest::Approx(0.034492466234275458).epsilon(1e-8));
  for (const auto& r : s.runs)
    if (r.name == "mt-sac-s3") {
      CHECK(r.state == "unfinished");
      CHECK(r.reached_steps == 100);
    }

  // the files, summary.json's shape and the Markdown's fewer-seeds mark
  const std::string out = root + "/summary";
  const std::string md = analyse::write_summary(s, out);
  for (const char* f : {"summary.md", "summary.json", "curves.svg", "curves_tasks.svg"})
    CHECK(util::file_exists(out + "/" + f));
  std::ifstream in(out + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j["methods"].contains("paco"));
  for (const char* k : {"runs", "finished", "final_mean", "final_std", "relaunches"})
    CHECK(j["methods"]["paco"].contains(k));
  CHECK(j["methods"]["mt-sac"]["runs"] == 3);
  CHECK(j["methods"]["mt-sac"]["finished"] == 2);
  CHECK(j["methods"]["mt-sac"]["final_mean"].get<double>() == doctest::Approx(0.25));
  CHECK(j["methods"]["mt-sac"]["welch"]["p"].get<double>() == doctest::Approx(0.0344924662));
  CHECK(j["methods"]["paco"]["welch"] == "reference");
  CHECK(j["runs"].size() == 6);
  CHECK(md.find("| 200 | 2 of 3 (fewer seeds) | 25.0 ± 7.1 % |") != std::string::npos);
  CHECK(md.find("| paco (reference) | 3 | 3 |") != std::string::npos);
  // the SVGs: a band and a line per method, a panel title per task
  std::ifstream svg_in(out + "/curves_tasks.svg");
  const std::string svg((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  CHECK(svg.find(">reach</text>") != std::string::npos);
  CHECK(svg.find(">push</text>") != std::string::npos);
  CHECK(svg.find("<polygon") != std::string::npos);

  // --reference names another method; an unknown one is one error line
  analyse::SummaryOptions o = options();
  o.reference = "mt-sac";
  const analyse::Summary r = analyse::summarize({root}, o);
  CHECK(r.reference == "mt-sac");
  CHECK(method(r, "paco").welch.t == doctest::Approx(3.7811767080232176).epsilon(1e-9));
  o.reference = "nope";
  CHECK_THROWS_AS(analyse::summarize({root}, o), util::Error);
}

TEST_CASE("summarize: methods of one preset differ by their learning settings, not run control") {
  const std::string root = test_util::scratch_dir("paco_summary", "naming");
  make_run(root, "a", "paco", 1, 100, {{100, 1, 1}}, ", \"sac.K\": 3");
  make_run(root, "b", "paco", 2, 100, {{100, 0, 0}}, ", \"sac.K\": 3");
  make_run(root, "c", "paco", 1, 100, {{100, 1, 0}}, ", \"sac.K\": 5");
  make_run(root, "d", "mt-sac", 1, 100, {{100, 0, 0}}, ", \"sac.K\": 1");
  // threads differ between every run (seed = threads in make_run): ignored as run control
  const analyse::Summary s = analyse::summarize({root}, options());
  REQUIRE(s.methods.size() == 3);
  CHECK(s.methods[0].name == "paco sac.K=3");
  CHECK(s.methods[0].runs.size() == 2);
  CHECK(s.methods[1].name == "paco sac.K=5");
  CHECK(s.methods[2].name == "mt-sac");  // one run: nothing differs
  // no "paco" method: the reference is the first
  CHECK(s.reference == "paco sac.K=3");
  // without the run-control list, threads tell the runs apart too
  const analyse::Summary all = analyse::summarize({root}, analyse::SummaryOptions{});
  CHECK(all.methods.size() == 4);
}

TEST_CASE("summarize: a sweep's point.json names method, seed, state and relaunches") {
  const std::string root = test_util::scratch_dir("paco_summary", "sweep");
  util::make_dirs(root + "/runs");
  write(root + "/plan.json", "{}");
  auto point = [&](const std::string& name, const std::string& meth, int seed,
                   const std::string& state, int relaunches, const std::string& reason) {
    write(root + "/runs/" + name + "/point.json",
          "{\"point\": \"" + name + "\", \"method\": \"" + meth + "\", \"seed\": " +
              std::to_string(seed) + ", \"seeds_tried\": [" + std::to_string(seed) +
              "], \"relaunches\": " + std::to_string(relaunches) + ", \"state\": \"" + state +
              "\", \"reason\": \"" + reason + "\", \"env_steps\": 200}");
  };
  make_run(root + "/runs", "mt-sac-s1", "mt-sac", 1, 200, {{100, 0, 0}, {200, 0.2, 0.2}});
  point("mt-sac-s1", "mt-sac", 101, "finished", 2, "");
  make_run(root + "/runs", "mt-sac-s2", "mt-sac", 2, 200, {{100, 0.2, 0.2}});
  point("mt-sac-s2", "mt-sac", 2, "failed", 0, "learner diverged in an update");
  util::make_dirs(root + "/runs/mt-sac-s3");
  point("mt-sac-s3", "mt-sac", 3, "pending", 0, "");
  make_run(root + "/runs", "paco-s1", "paco", 1, 200, {{100, 0.2, 0.2}, {200, 0.6, 0.6}});
  point("paco-s1", "paco", 1, "finished", 0, "");
  make_run(root + "/runs", "paco-s2", "paco", 2, 200, {{100, 0.4, 0.4}, {200, 0.8, 0.8}});
  point("paco-s2", "paco", 2, "running", 0, "");  // reached its end, but not marked finished

  const analyse::Summary s = analyse::summarize({root}, options());
  CHECK(s.naming == "point.json");
  REQUIRE(s.runs.size() == 5);
  const analyse::MethodSummary& m = method(s, "mt-sac");
  CHECK(m.runs.size() == 3);
  CHECK(m.finished == 1);
  CHECK(m.failed == 1);
  CHECK(m.relaunches == 2);
  CHECK(s.runs[0].seed == 101);  // the point's seed (a relaunch's), not config.json's
  CHECK(s.runs[2].state == "pending");
  CHECK(s.runs[2].evals.empty());
  CHECK(has_warning(s, "mt-sac-s3: no eval.csv"));
  const analyse::MethodSummary& p = method(s, "paco");
  CHECK(p.finished == 1);
  CHECK(p.final.n == 1);
  CHECK(p.final.mean == doctest::Approx(0.6));
  CHECK(p.curve[1].success.n == 2);  // the running point's partial curve is included
  CHECK_FALSE(m.welch.valid);        // one finished seed on each side
  const nlohmann::json j = analyse::summary_json(s);
  CHECK(j["methods"]["mt-sac"]["relaunches"] == 2);
  CHECK(j["methods"]["mt-sac"]["welch"]["valid"] == false);
  CHECK(j["methods"]["mt-sac"]["welch"]["t"].is_null());
}

TEST_CASE("summarize: missing or corrupt files are warnings; the run still counts") {
  const std::string root = test_util::scratch_dir("paco_summary", "corrupt");
  make_run(root, "ok-s1", "paco", 1, 200, {{100, 0.2, 0.2}, {200, 0.4, 0.4}});
  // a torn last line (a running job), a garbage line in the middle, no eval.csv, bad JSON
  make_run(root, "torn-s2", "paco", 2, 200, {{100, 0.4, 0.4}});
  {
    std::ofstream f(root + "/torn-s2/eval.csv", std::ios::app);
    f << "200,0,10,0.5,1,0.5";
  }
  make_run(root, "garbage-s3", "paco", 3, 200, {{100, 0.6, 0.6}});
  {
    std::ofstream f(root + "/garbage-s3/eval.csv", std::ios::app);
    f << "oops,not,numbers\n200,0,10,0.9,1,0.9,0.9,1,1\n";
  }
  make_run(root, "noeval-s4", "paco", 4, 200, {});
  std::remove((root + "/noeval-s4/eval.csv").c_str());
  make_run(root, "badjson-s5", "paco", 5, 200, {{100, 0, 0}, {200, 0, 0}});
  write(root + "/badjson-s5/config.json", "{\"preset\": ");
  write(root + "/ok-s1/events.jsonl", "{\"env_steps\": 150, \"task\": \"reach\"\n");
  const analyse::Summary s = analyse::summarize({root}, options());
  CHECK(s.runs.size() == 5);
  CHECK(has_warning(s, "torn-s2/eval.csv: line 3 is not 9 numbers: ignored (a torn last line?)"));
  CHECK(has_warning(s, "garbage-s3/eval.csv: line 3 is not 9 numbers: it and the lines after"));
  CHECK(has_warning(s, "noeval-s4: no eval.csv"));
  CHECK(has_warning(s, "badjson-s5/config.json: not valid JSON"));
  CHECK(has_warning(s, "ok-s1/events.jsonl: 1 line(s) not an event"));
  // the rows before a bad line are kept; the run without a config falls back to its folder name
  const analyse::MethodSummary& p = method(s, "paco");
  CHECK(p.runs.size() == 4);
  CHECK(p.finished == 1);  // only ok-s1 reached 200
  CHECK(p.curve[0].success.n == 3);
  CHECK(method(s, "badjson").runs.size() == 1);
  CHECK(s.naming == "config + folder name");
  // the outputs are written for all of it
  analyse::write_summary(s, root + "/out");
  CHECK(util::file_exists(root + "/out/summary.json"));
}

TEST_CASE("summarize: folder names without configs, stability counts, --until, bad sources") {
  const std::string root = test_util::scratch_dir("paco_summary", "committed");
  for (int seed : {1, 2}) {
    const std::string d = make_run(root, "paco_s" + std::to_string(seed), "paco", seed, 300,
                                   {{100, 0.2, 0.2}, {200, 0.4, 0.4}, {300, 0.6, 0.6 * seed}});
    std::remove((d + "/config.json").c_str());
  }
  const std::string d3 = make_run(root, "paco_s3", "paco", 3, 300, {{100, 0.2, 0.2}});
  std::remove((d3 + "/config.json").c_str());
  // events: two single lines (one masked and reset) and a window's summed line; one past --until
  write(
      root + "/paco_s1/events.jsonl",
      "{\"env_steps\": 150, \"task\": \"reach\", \"J\": 4000, \"masked\": true, \"reset\": true}\n"
      "{\"env_steps\": 120, \"task\": \"push\", \"J\": 5000, \"masked\": false, \"reset\": false}\n"
      "{\"env_steps\": 190, \"task\": \"push\", \"summed_updates\": 5, \"masked_updates\": 3, "
      "\"reset_updates\": 1}\n"
      "{\"env_steps\": 250, \"task\": \"push\", \"J\": 5000, \"masked\": true, \"reset\": true}\n");
  write(root + "/paco_s1/train.csv",
        "env_steps,total_masked,total_resets,env_faults\n100,0,0,0\n200,4,2,1\n300,9,5,1\n");

  analyse::Summary s = analyse::summarize({root}, options());
  CHECK(s.naming == "folder name");
  REQUIRE(s.methods.size() == 1);
  const analyse::MethodSummary& m = s.methods[0];
  CHECK(m.name == "paco");
  CHECK(m.finished == 2);  // the two that went as far as the furthest run
  CHECK(m.final.mean == doctest::Approx(0.5 * (0.6 + 0.9)).epsilon(1e-12));
  CHECK(s.runs[0].seed == 1);
  CHECK(s.runs[0].explosions == 8);
  CHECK(s.runs[0].event_masked == 5);
  CHECK(s.runs[0].event_reset == 3);
  CHECK(s.runs[0].first_explosion_steps == 120);
  CHECK(s.runs[0].total_masked == 9);
  CHECK(s.runs[0].env_faults == 1);
  CHECK(s.runs[1].total_masked == -1);  // no train.csv

  // --until 200: evaluations, events and train.csv rows after it are left out
  analyse::SummaryOptions o = options();
  o.until = 200;
  s = analyse::summarize({root}, o);
  const analyse::MethodSummary& u = s.methods[0];
  CHECK(u.finished == 2);
  CHECK(u.final_steps == 200);
  CHECK(u.final.mean == doctest::Approx(0.4).epsilon(1e-12));
  CHECK(u.curve.size() == 2);
  CHECK(s.runs[0].explosions == 7);
  CHECK(s.runs[0].total_masked == 4);

  // run folders given one by one (each once), the same as their folder
  const analyse::Summary one =
      analyse::summarize({root + "/paco_s1", root + "/paco_s2", root + "/paco_s1/"}, options());
  CHECK(one.runs.size() == 2);
  // not a folder, a folder without runs: one error line
  CHECK_THROWS_AS(analyse::summarize({root + "/nope"}, options()), util::Error);
  const std::string empty = test_util::scratch_dir("paco_summary", "empty");
  CHECK_THROWS_AS(analyse::summarize({empty}, options()), util::Error);
}
