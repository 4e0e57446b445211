// The `benchmark` key on the trainer's side.
#include "train/benchmark_key.h"

#include "util/error.h"

namespace app {

env::Benchmark benchmark_of_text(const std::string& text) {
  env::Benchmark b;
  try {
    b = env::Benchmark::parse(text);
  } catch (const util::Error& e) {
    // the parser's line without its own "benchmark 'x': " lead
    std::string why = e.what();
    const size_t colon = why.find(": ");
    if (why.rfind("benchmark", 0) == 0 && colon != std::string::npos) why = why.substr(colon + 2);
    util::fail("config key 'benchmark' = '%s': %s", text.c_str(), why.c_str());
  }
  const std::vector<std::string> missing = b.unavailable();
  if (!missing.empty()) {
    std::string list;
    for (const std::string& n : missing) list += (list.empty() ? "" : ", ") + n;
    util::fail("config key 'benchmark' = '%s': %zu task(s) not implemented in this build: %s",
               text.c_str(), missing.size(), list.c_str());
  }
  return b;
}

env::Benchmark benchmark_of(const TrainConfig& c) { return benchmark_of_text(c.benchmark); }

std::string benchmark_label(const env::Benchmark& b) {
  return util::fmt("%s (%d task%s)", b.text().c_str(), b.size(), b.size() == 1 ? "" : "s");
}

void write_benchmark_record(CheckpointWriter& w, const env::Benchmark& b) {
  util::ByteWriter& s = w.section("benchmark");
  s.put_string(b.text());
  s.put<uint64_t>((uint64_t)b.size());
  for (const std::string& name : b.tasks()) s.put_string(name);
}

env::Benchmark checkpoint_benchmark(const CheckpointReader& r, const nlohmann::json& config) {
  if (!r.has("benchmark")) {
    // before the record: the config's key, or MT10 (before the key)
    const auto it = config.find("benchmark");
    return benchmark_of_text(it != config.end() && it->is_string() ? it->get<std::string>()
                                                                   : "mt10");
  }
  util::ByteReader s = r.section("benchmark");
  const std::string text = s.get_string();
  const uint64_t n = s.get<uint64_t>();
  std::vector<std::string> tasks;
  for (uint64_t i = 0; i < n && i < 1000; ++i) tasks.push_back(s.get_string());
  s.expect_done();
  const env::Benchmark b = benchmark_of_text(text);
  if (tasks != b.tasks())
    util::fail(
        "%s: its benchmark record lists %zu task(s) (first %s) that are not what '%s' "
        "names in this build (%s)",
        r.path().c_str(), tasks.size(), tasks.empty() ? "none" : tasks[0].c_str(), text.c_str(),
        benchmark_label(b).c_str());
  return b;
}

void require_same_benchmark(const std::string& ckpt, const env::Benchmark& trained,
                            const std::string& asked) {
  if (asked.empty()) return;
  const env::Benchmark want = benchmark_of_text(asked);
  if (want != trained)
    util::fail("%s: checkpoint was trained on %s, this run asks for %s", ckpt.c_str(),
               benchmark_label(trained).c_str(), benchmark_label(want).c_str());
}

}  // namespace app
