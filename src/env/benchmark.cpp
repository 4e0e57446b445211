#include "env/benchmark.h"

#include <algorithm>
#include <cctype>

#include "env/registry.h"
#include "env/task_vectors.h"
#include "util/error.h"
#include "util/text.h"

namespace env {

namespace {

const char* const kForms = "mt10, mt50, mt1:<task> or a comma list of task names";

// text without surrounding spaces, lower case
std::string normalised(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace((unsigned char)s[a])) ++a;
  while (b > a && std::isspace((unsigned char)s[b - 1])) --b;
  std::string out = s.substr(a, b - a);
  for (char& c : out) c = (char)std::tolower((unsigned char)c);
  return out;
}

// a name without Meta-World's "-v2" suffix
std::string without_v2(const std::string& name) {
  if (name.size() > 3 && name.compare(name.size() - 3, 3, "-v2") == 0)
    return name.substr(0, name.size() - 3);
  return name;
}

std::vector<std::string> all_names() {
  std::vector<std::string> names;
  for (int i = 0; i < kMT50Count; ++i) names.push_back(mt50_name(i));
  return names;
}

// a task name of the benchmark text, checked: Meta-World's name (the suffix dropped)
std::string task_name(const std::string& item, const std::string& text, bool keywords_too) {
  if (item.empty())
    util::fail("benchmark '%s': an empty task name (expected %s)", text.c_str(), kForms);
  const std::string name = without_v2(item);
  if (mt50_index(name) >= 0) return name;
  std::vector<std::string> near = all_names();
  if (keywords_too) near.insert(near.begin(), {"mt10", "mt50"});
  util::fail("benchmark '%s': unknown task '%s'%s", text.c_str(), item.c_str(),
             util::did_you_mean(name, near).c_str());
}

}  // namespace

Benchmark::Benchmark() : text_("mt10"), goals_(Goals::mt10) {
  for (int t = 0; t < kMT10Count; ++t) tasks_.push_back(kMT10Names[t]);
}

Benchmark Benchmark::parse(const std::string& raw) {
  const std::string text = normalised(raw);
  Benchmark b;
  if (text.empty()) util::fail("benchmark: empty (expected %s)", kForms);
  if (text == "mt10") return b;
  b.tasks_.clear();
  if (text == "mt50") {
    b.tasks_ = all_names();
    b.goals_ = Goals::mt50;
    b.text_ = text;
    return b;
  }
  if (text == "mt1") util::fail("benchmark 'mt1': name the task, as mt1:<task> (mt1:reach)");
  if (text.rfind("mt1:", 0) == 0) {
    b.tasks_.push_back(task_name(normalised(text.substr(4)), text, false));
    b.goals_ = Goals::mt1;
    b.text_ = "mt1:" + b.tasks_[0];
    return b;
  }
  // a custom list, in the given order, each name once
  b.goals_ = Goals::mt50;
  std::vector<std::string> items;
  size_t at = 0;
  for (;;) {
    const size_t comma = text.find(',', at);
    items.push_back(normalised(text.substr(at, comma == std::string::npos ? comma : comma - at)));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  for (size_t i = 0; i < items.size(); ++i) {
    const std::string name = task_name(items[i], text, items.size() == 1);
    auto seen = std::find(b.tasks_.begin(), b.tasks_.end(), name);
    if (seen != b.tasks_.end()) {
      // a repeat: perhaps a near task was meant (one not listed yet)
      std::vector<std::string> near;
      for (const std::string& n : all_names())
        if (std::find(b.tasks_.begin(), b.tasks_.end(), n) == b.tasks_.end()) near.push_back(n);
      util::fail("benchmark '%s': task '%s' is listed twice (items %d and %zu)%s", text.c_str(),
                 name.c_str(), (int)(seen - b.tasks_.begin()) + 1, i + 1,
                 util::did_you_mean(name, near).c_str());
    }
    b.tasks_.push_back(name);
  }
  b.text_.clear();
  for (size_t i = 0; i < b.tasks_.size(); ++i) b.text_ += (i ? "," : "") + b.tasks_[i];
  return b;
}

int Benchmark::index(const std::string& name) const {
  const std::string n = without_v2(name);
  for (size_t i = 0; i < tasks_.size(); ++i)
    if (tasks_[i] == n) return (int)i;
  return -1;
}

std::string Benchmark::goals_text() const {
  switch (goals_) {
    case Goals::mt10:
      return "MT10(seed=0)";
    case Goals::mt50:
      return "MT50(seed=0)";
    case Goals::mt1:
      return "MT1(" + tasks_[0] + ", seed=0)";
  }
  return "";
}

std::vector<double> Benchmark::task_vectors() const {
  if (goals_ == Goals::mt10) return mt10_task_vectors(0);
  if (goals_ == Goals::mt1) return mt1_task_vectors(tasks_[0], 0);
  // MT50(seed=0)'s rows of each listed task (all fifty in MT50 order for "mt50")
  const std::vector<double> all = mt50_task_vectors(0);
  std::vector<double> out;
  out.reserve(tasks_.size() * kGoalsPerTask * 6);
  for (const std::string& name : tasks_) {
    const size_t first = (size_t)mt50_index(name) * kGoalsPerTask * 6;
    out.insert(out.end(), all.begin() + first, all.begin() + first + kGoalsPerTask * 6);
  }
  return out;
}

std::vector<std::string> Benchmark::unavailable() const {
  std::vector<std::string> out;
  for (const std::string& name : tasks_)
    if (!mt50_task_available(mt50_index(name))) out.push_back(name);
  return out;
}

std::string task_vectors_csv(const Benchmark& benchmark) {
  const std::vector<double> v = benchmark.task_vectors();
  std::string out = "env,index,v0,v1,v2,v3,v4,v5\n";
  for (int t = 0; t < benchmark.size(); ++t) {
    const std::string& name = benchmark.tasks()[t];
    const int dim = sampling_spec(name)->vec_dim;
    for (int g = 0; g < kGoalsPerTask; ++g) {
      out += name + "-v2," + std::to_string(g);
      const double* row = &v[((size_t)t * kGoalsPerTask + g) * 6];
      for (int k = 0; k < 6; ++k) out += "," + (k < dim ? util::repr_double(row[k]) : "");
      out += '\n';
    }
  }
  return out;
}

}  // namespace env
