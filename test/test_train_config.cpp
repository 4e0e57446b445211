// Tests of the trainer's resolved configuration: every preset x profile resolves to exactly what
// the program resolved before the key tables were merged (config JSON and learning hash, so old
// runs' config.json and checkpoints still load and resume), every key survives config.json,
// --help and the Markdown tables list every key but the test fixtures', and the docs embed the
// program's own tables.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "paco/config.h"
#include "scratch.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/fs.h"

namespace {

// the whole content of a file ("" if absent)
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_train_config", name);
}

// run the main binary with arguments; the exit code, stdout in *out (stderr: to err.txt in dir)
int run_main(const std::string& args, const std::string& dir, std::string* out) {
  const std::string cmd = std::string("'") + PACO_MAIN_BINARY + "' " + args + " >'" + dir +
                          "/out.txt' 2>'" + dir + "/err.txt'";
  const int st = std::system(cmd.c_str());
  *out = slurp(dir + "/out.txt");
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// the config keys of a resolved config (without the build section and the run folder)
nlohmann::json keys_of(nlohmann::json j) {
  j.erase("build");
  j.erase("run_dir");
  return j;
}

// write a setup's resolved config as a run folder's config.json and load it back
std::unique_ptr<app::Setup> round_trip(const app::Setup& s, const std::string& dir) {
  util::make_dirs(dir);
  const std::string text = s.resolved().dump(2) + "\n";
  util::write_file_atomic(dir + "/config.json", text.data(), text.size());
  return app::load_run_setup(dir);
}

// a valid value of the field other than its current one, as text
std::string other_value(const app::ConfigTable& t, const app::ConfigField& f) {
  using Type = app::ConfigField::Type;
  // a text key whose texts are checked: another valid benchmark
  if (f.key == "benchmark") return "mt1:reach";
  const nlohmann::json v = t.value_json(f);
  const bool ranged = f.lo <= f.hi;
  switch (f.type) {
    case Type::Int32:
    case Type::Int64: {
      const double x = v.get<double>();
      return util::fmt("%.0f", !ranged || x + 1 <= f.hi ? x + 1 : x - 1);
    }
    case Type::Float64: {
      // not a whole number (the double path); the middle of a bounded range if out of it
      const double x = v.get<double>();
      double y = x + 0.25;
      if (ranged && (y > f.hi || y < f.lo)) y = 0.5 * (f.lo + f.hi);
      return util::fmt("%.17g", y);
    }
    case Type::Bool:
      return v.get<bool>() ? "false" : "true";
    case Type::String:
      return v.get<std::string>() + "other value/with spaces";
    case Type::Choice:
      for (auto& c : f.choices)
        if (c != v.get<std::string>()) return c;
  }
  FAIL("no other value for " << f.key);
  return "";
}

}  // namespace

TEST_CASE("every preset x profile resolves as before the tables were merged (JSON and hash)") {
  // written by the binary of commit a709c5b (train --preset P --profile Q --print-config) and
  // by its ConfigTable::learning_hash(), before the change; the entries of the later preset
  // paco-reference and profile reference by the binary of the branch that added them
  std::ifstream in(std::string(PACO_SOURCE_DIR) + "/test/fixtures/config_resolved.json");
  REQUIRE(in);
  nlohmann::json fx;
  in >> fx;
  const nlohmann::json& resolved = fx["resolved"];
  const nlohmann::json& hashes = fx["learning_hash"];
  // every preset but those added after the fixture was written, x every profile, + the toy's
  const size_t added_later = 1;  // paco-subspace
  CHECK(resolved.size() == (paco::presets().size() - added_later) * app::profiles().size() + 1);
  size_t compared = 0;
  for (auto it = resolved.begin(); it != resolved.end(); ++it) {
    const std::string name = it.key();
    INFO(name);
    const bool toy = name.rfind("toy:", 0) == 0;
    const std::string pq = toy ? name.substr(4) : name;
    const std::string preset = pq.substr(0, pq.find('/')), profile = pq.substr(pq.find('/') + 1);
    auto s = app::make_setup(toy ? "toy" : "mt10", preset, profile);
    // as text: 3000 and 3000.0 are equal JSON numbers but not equal config.json files
    CHECK(keys_of(s->table.to_json()).dump() == it.value().dump());
    CHECK(util::fmt("%016llx", (unsigned long long)s->table.learning_hash()) ==
          hashes[name].get<std::string>());
    ++compared;
  }
  CHECK(compared == 49);
  // a preset sets exactly what its table row says, a profile likewise
  auto s = app::make_setup("mt10", "mh-sac", "tiny");
  CHECK(s->table.value_text("sac.K") == "10");
  CHECK(s->table.value_text("sac.hidden") == "32");
}

TEST_CASE("every key round-trips through config.json; a non-default value of each survives") {
  const std::string d = scratch("roundtrip");
  // all keys at once, for every preset x profile
  for (auto& p : paco::presets())
    for (auto& q : app::profiles()) {
      INFO(p.name << "/" << q.name);
      auto s = app::make_setup("mt10", p.name, q.name);
      s->table.set_text("run_dir", d + "/" + p.name + "-" + q.name, "test");
      auto back = round_trip(*s, s->train.run_dir);
      CHECK(back->table.to_json().dump() == s->table.to_json().dump());
      CHECK(back->table.learning_hash() == s->table.learning_hash());
    }
  // each key on its own set to another value (the backend key: by the toy backend's run below)
  const auto defaults = app::make_setup("mt10", "paco", "paper");
  int n = 0;
  for (auto& f : defaults->table.fields()) {
    if (f.key == "backend") continue;
    INFO(f.key);
    auto s = app::make_setup("mt10", "paco", "paper");
    const std::string before = s->table.value_text(f.key);
    s->table.set_text(f.key, other_value(s->table, f), "test");
    const std::string after = s->table.value_text(f.key);
    CHECK(after != before);
    const std::string dir = d + "/key" + std::to_string(n++);
    if (f.key != "run_dir") s->table.set_text("run_dir", dir, "test");
    auto back = round_trip(*s, f.key == "run_dir" ? dir : s->train.run_dir);
    CHECK(back->table.value_text(f.key) == after);
    CHECK(back->table.to_json().dump() == s->table.to_json().dump());
  }
  CHECK(n == (int)defaults->table.fields().size() - 1);
  // the toy backend's run (its keys are hidden but work)
  auto toy = app::make_setup("toy", "paco", "tiny");
  toy->table.set_text("toy.lr", "0.07", "test");
  toy->table.set_text("run_dir", d + "/toy", "test");
  auto back = round_trip(*toy, d + "/toy");
  CHECK(back->train.backend == "toy");
  CHECK(back->table.to_json().dump() == toy->table.to_json().dump());
}

TEST_CASE("train --config reads back what --print-config wrote") {
  const std::string d = scratch("cli");
  std::string first, second;
  REQUIRE(run_main("train --preset mt-sac --profile small --run-dir " + d +
                       "/r --set sac.gamma=0.97 --set note=x --print-config",
                   d, &first) == 0);
  std::ofstream(d + "/c.json") << first;
  REQUIRE(run_main("train --config " + d + "/c.json --print-config", d, &second) == 0);
  const nlohmann::json a = nlohmann::json::parse(first), b = nlohmann::json::parse(second);
  CHECK(keys_of(a) == keys_of(b));
  CHECK(b["run_dir"] == a["run_dir"]);
  CHECK(b["sac.gamma"] == 0.97);
  // a config file's bad value: one line naming the file and the key
  std::ofstream(d + "/bad.json") << "{\"sac.K\": 0}";
  std::string out;
  CHECK(run_main("train --config " + d + "/bad.json --print-config", d, &out) == 2);
  const std::string err = slurp(d + "/err.txt");
  CHECK(err.find("bad.json: config key 'sac.K' = '0': expected an integer in [1, 256]") !=
        std::string::npos);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
}

TEST_CASE("--help and config --markdown list every key but the test fixture's") {
  const std::string d = scratch("help");
  const auto s = app::make_setup("mt10", "paco", "paper");
  const std::string md = app::config_markdown(s->table);
  std::string help, toy_help, printed;
  REQUIRE(run_main("train --help", d, &help) == 0);
  REQUIRE(run_main("train --backend toy --help", d, &toy_help) == 0);
  REQUIRE(run_main("config --markdown", d, &printed) == 0);
  CHECK(printed == md);
  for (auto& f : s->table.fields()) {
    INFO(f.key);
    const bool listed = help.find("\n  " + f.key + " ") != std::string::npos;
    CHECK(listed == !f.hidden);
    CHECK((md.find("| `" + f.key + "` |") != std::string::npos) == !f.hidden);
  }
  CHECK(s->table.find("backend")->hidden);
  CHECK(help.find("backend") == std::string::npos);
  CHECK(help.find("toy") == std::string::npos);
  CHECK(md.find("backend") == std::string::npos);
  CHECK(toy_help.find("toy.") == std::string::npos);
  // every preset and profile with its meaning and what it sets
  for (auto& p : paco::presets()) {
    CHECK(help.find(p.meaning) != std::string::npos);
    CHECK(md.find("| `" + p.name + "` | " + p.meaning) != std::string::npos);
    for (auto& kv : p.sets)
      CHECK(md.find("`sac." + kv.first + "=" + kv.second + "`") != std::string::npos);
  }
  for (auto& p : app::profiles()) {
    CHECK(help.find(p.meaning) != std::string::npos);
    CHECK(md.find("| `" + p.name + "` | " + p.meaning) != std::string::npos);
  }
  // the key table's row for one key, in full
  CHECK(md.find("| `sac.tau` | number | 0.005 | (0, 1] | fixed | Polyak rate of the target "
                "critics |") != std::string::npos);
  CHECK(md.find("| `env_steps` | int | 20000000 | [1, 1e+12] | may change |") != std::string::npos);
  std::string out;
  CHECK(run_main("config", d, &out) == 2);
  CHECK(slurp(d + "/err.txt").find("--markdown") != std::string::npos);
}

TEST_CASE("docs/training.md embeds the program's configuration tables") {
  const std::string path = std::string(PACO_SOURCE_DIR) + "/docs/training.md";
  const std::string doc = slurp(path);
  const std::string begin = "<!-- config-keys:begin -->\n", end = "<!-- config-keys:end -->";
  const size_t b = doc.find(begin), e = doc.find(end);
  if (doc.empty() || b == std::string::npos || e == std::string::npos || e < b) {
    MESSAGE("skipped: " << path << " has no config-keys markers");
    return;
  }
  const auto s = app::make_setup("mt10", "paco", "paper");
  const std::string md = app::config_markdown(s->table);
  // the region between the markers is exactly `paco_mt10 config --markdown`
  CHECK_MESSAGE(doc.substr(b + begin.size(), e - b - begin.size()) == md,
                "run/config_docs.sh puts the output of ./paco_mt10 config --markdown there");
  // that script on a copy: the tables in place, the rest of the file as it was
  const std::string d = scratch("docs");
  std::ofstream(d + "/training.md") << doc;
  const std::string cmd = "bash '" + std::string(PACO_SOURCE_DIR) + "/run/config_docs.sh' '" +
                          PACO_MAIN_BINARY + "' '" + d + "/training.md'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string fixed = slurp(d + "/training.md");
  CHECK(fixed == doc.substr(0, b + begin.size()) + md + doc.substr(e));
}
