// Reading run folders, grouping them into methods, the statistics over seeds and the three kinds
// of output (summary.json, summary.md, the SVG curves).
#include "analyse/summary.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "analyse/svg.h"
#include "util/error.h"
#include "util/fs.h"

namespace analyse {

namespace fs = std::filesystem;

namespace {

bool is_run_dir(const fs::path& d) {
  for (const char* f : {"eval.csv", "config.json", "point.json"})
    if (fs::is_regular_file(d / f)) return true;
  return false;
}

// a JSON file, or null with a warning (missing files are no warning: `missing` says so)
nlohmann::json read_json(const fs::path& p, std::vector<std::string>* warnings, bool* missing) {
  *missing = !fs::exists(p);
  if (*missing) return nullptr;
  std::ifstream in(p);
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) {
      warnings->push_back(p.string() + ": not a JSON object: ignored");
      return nullptr;
    }
    return j;
  } catch (const std::exception&) {
    warnings->push_back(p.string() + ": not valid JSON: ignored");
    return nullptr;
  }
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// a whole cell as a number ("nan" and "inf" included); false if it is not one
bool parse_number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// the rows of a CSV file with a header: the header's columns and every row that parses as
// numbers with the header's width. A bad row ends the reading with a warning (a torn last line
// of a running job says so)
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return (int)i;
    return -1;
  }
};
bool read_csv(const fs::path& p, CsvTable* t, std::vector<std::string>* warnings) {
  std::ifstream in(p);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    warnings->push_back(p.string() + ": empty (no header)");
    return true;
  }
  t->columns = split_csv(line);
  std::vector<std::string> lines;
  while (std::getline(in, line))
    if (!line.empty()) lines.push_back(line);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> cells = split_csv(lines[i]);
    std::vector<double> row(cells.size());
    bool ok = cells.size() == t->columns.size();
    for (size_t c = 0; ok && c < cells.size(); ++c) ok = parse_number(cells[c], &row[c]);
    if (!ok) {
      const bool last = i + 1 == lines.size();
      warnings->push_back(util::fmt(
          "%s: line %zu is not %zu numbers: %s", p.string().c_str(), i + 2, t->columns.size(),
          last ? "ignored (a torn last line?)" : "it and the lines after it ignored"));
      break;
    }
    t->rows.push_back(std::move(row));
  }
  return true;
}

int64_t json_int(const nlohmann::json& j, const char* key, int64_t fallback) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return fallback;
  return j[key].get<int64_t>();
}
bool json_bool(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() && j[key].get<bool>();
}
std::string json_string(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_string()) return "";
  return j[key].get<std::string>();
}

// "paco_s2" -> ("paco", 2), "mt-sac-s10" -> ("mt-sac", 10), "x-3" -> ("x", 3); none -> (name, -1)
std::pair<std::string, int64_t> strip_seed(const std::string& name) {
  size_t end = name.size(), digits = end;
  while (digits > 0 && std::isdigit((unsigned char)name[digits - 1])) --digits;
  if (digits == end || digits == 0) return {name, -1};
  size_t cut = digits;
  if (cut > 0 && (name[cut - 1] == 's' || name[cut - 1] == 'S')) --cut;
  if (cut > 0 && (name[cut - 1] == '_' || name[cut - 1] == '-') && cut > 1)
    return {name.substr(0, cut - 1), std::atoll(name.c_str() + digits)};
  return {name, -1};
}

// a config value as it reads in a method name
std::string value_text(const nlohmann::json& v) {
  if (v.is_null()) return "(unset)";
  if (v.is_string()) return v.get<std::string>().empty() ? "\"\"" : v.get<std::string>();
  return v.dump();
}

}  // namespace

std::vector<std::string> find_run_dirs(const std::string& source) {
  const fs::path src(source);
  if (!fs::is_directory(src)) util::fail("summarize: %s is not a folder", source.c_str());
  if (is_run_dir(src)) return {src.string()};
  const fs::path base = fs::is_directory(src / "runs") ? src / "runs" : src;
  std::vector<std::string> dirs;
  for (const auto& e : fs::directory_iterator(base))
    if (e.is_directory() && is_run_dir(e.path())) dirs.push_back(e.path().string());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

RunInfo read_run(const std::string& dir, int64_t until, std::vector<std::string>* warnings) {
  RunInfo r;
  const fs::path d(dir);
  r.dir = dir;
  r.name = d.filename().string();
  if (r.name.empty()) r.name = d.parent_path().filename().string();
  bool missing = false;

  // point.json (a sweep's grid point)
  const nlohmann::json point = read_json(d / "point.json", warnings, &missing);
  if (point.is_object()) {
    r.has_point = true;
    r.method = json_string(point, "method");
    if (r.method.empty()) {
      warnings->push_back(dir + "/point.json: no \"method\": the folder name is used");
      r.method = strip_seed(r.name).first;
    }
    r.seed = json_int(point, "seed", -1);
    r.relaunches = (int)json_int(point, "relaunches", 0);
    r.state = json_string(point, "state");
    r.reason = json_string(point, "reason");
    if (r.state.empty()) r.state = "pending";
  }

  // config.json: the preset, the seed and how far the run was to go
  const nlohmann::json cfg = read_json(d / "config.json", warnings, &missing);
  if (cfg.is_object()) {
    r.has_config = true;
    r.config = cfg;
    r.preset = json_string(cfg, "preset");
    if (r.seed < 0) r.seed = json_int(cfg, "seed", -1);
    const int64_t total = json_int(cfg, "env_steps", -1), stop = json_int(cfg, "stop_after", 0);
    r.target_steps = stop > 0 && total > 0 ? std::min(stop, total) : total;
  }
  if (r.seed < 0 && !r.has_point) r.seed = strip_seed(r.name).second;

  // eval.csv: success_mean and success_<task> at every evaluation up to --until
  CsvTable ev;
  if (!read_csv(d / "eval.csv", &ev, warnings)) {
    warnings->push_back(dir + ": no eval.csv (counted, with no evaluation)");
  } else if (!ev.columns.empty()) {
    const int c_steps = ev.column("env_steps"), c_mean = ev.column("success_mean");
    if (c_steps < 0 || c_mean < 0) {
      warnings->push_back(dir + "/eval.csv: no env_steps or success_mean column: ignored");
    } else {
      std::vector<int> task_cols;
      for (size_t c = 0; c < ev.columns.size(); ++c)
        if (ev.columns[c].rfind("success_", 0) == 0 && (int)c != c_mean) {
          task_cols.push_back((int)c);
          r.tasks.push_back(ev.columns[c].substr(8));
        }
      for (const auto& row : ev.rows) {
        if (!std::isfinite(row[c_steps])) continue;
        const int64_t steps = (int64_t)row[c_steps];
        r.reached_steps = std::max(r.reached_steps, steps);
        if (until > 0 && steps > until) continue;
        EvalPoint e;
        e.env_steps = steps;
        e.success = row[c_mean];
        for (int c : task_cols) e.task.push_back(row[c]);
        r.evals.push_back(std::move(e));
      }
      std::stable_sort(r.evals.begin(), r.evals.end(), [](const EvalPoint& a, const EvalPoint& b) {
        return a.env_steps < b.env_steps;
      });
    }
  }

  // events.jsonl: one line per task-update with J > epsilon (or a window's summed line)
  std::ifstream events(d / "events.jsonl");
  if (events) {
    r.has_events = true;
    std::string line;
    int bad = 0;
    while (std::getline(events, line)) {
      if (line.empty()) continue;
      nlohmann::json e;
      try {
        e = nlohmann::json::parse(line);
      } catch (const std::exception&) {
        ++bad;
        continue;
      }
      const int64_t steps = json_int(e, "env_steps", -1);
      if (!e.is_object() || steps < 0) {
        ++bad;
        continue;
      }
      if (until > 0 && steps > until) continue;
      if (e.contains("summed_updates")) {
        r.explosions += json_int(e, "summed_updates", 0);
        r.event_masked += json_int(e, "masked_updates", 0);
        r.event_reset += json_int(e, "reset_updates", 0);
      } else {
        r.explosions += 1;
        r.event_masked += json_bool(e, "masked") ? 1 : 0;
        r.event_reset += json_bool(e, "reset") ? 1 : 0;
      }
      if (r.first_explosion_steps < 0 || steps < r.first_explosion_steps)
        r.first_explosion_steps = steps;
    }
    if (bad > 0)
      warnings->push_back(
          util::fmt("%s/events.jsonl: %d line(s) not an event: ignored", dir.c_str(), bad));
  }

  // train.csv's last row up to --until: the trainer's totals of masked task-updates and w-resets
  CsvTable tr;
  if (read_csv(d / "train.csv", &tr, warnings) && !tr.rows.empty()) {
    const int c_steps = tr.column("env_steps"), c_m = tr.column("total_masked"),
              c_r = tr.column("total_resets"), c_f = tr.column("env_faults");
    const std::vector<double>* last = nullptr;
    for (const auto& row : tr.rows)
      if (c_steps >= 0 && std::isfinite(row[c_steps]) && (until <= 0 || row[c_steps] <= until))
        last = &row;
    if (last) {
      if (c_m >= 0) r.total_masked = (int64_t)(*last)[c_m];
      if (c_r >= 0) r.total_resets = (int64_t)(*last)[c_r];
      if (c_f >= 0) r.env_faults = (int64_t)(*last)[c_f];
    }
  }

  // finished: a sweep point says so; a plain run reached the env steps its config asked for;
  // with --until, reaching that step counts (runs are compared up to it)
  if (r.has_point) {
    r.finished = r.state == "finished" || (until > 0 && r.reached_steps >= until);
  } else if (r.target_steps > 0) {
    r.finished = r.reached_steps >= (until > 0 ? std::min(until, r.target_steps) : r.target_steps);
  } else if (until > 0) {
    r.finished = r.reached_steps >= until;
  }
  if (!r.has_point)
    r.state = r.finished ? "finished" : r.target_steps > 0 || until > 0 ? "unfinished" : "";
  return r;
}

namespace {

// methods of the runs without point.json: config.json's preset plus each setting that differs
// between the runs of that preset, else the folder name without its seed suffix. Returns how
// methods were named
std::string name_methods(std::vector<RunInfo>& runs, const std::set<std::string>& ignore) {
  std::set<std::string> ways;
  // the keys that tell runs of one preset apart
  std::map<std::string, std::vector<RunInfo*>> by_preset;
  for (auto& r : runs)
    if (!r.has_point && r.has_config) by_preset[r.preset].push_back(&r);
  for (auto& [preset, group] : by_preset) {
    std::set<std::string> keys, differing;
    for (RunInfo* r : group)
      for (auto it = r->config.begin(); it != r->config.end(); ++it) keys.insert(it.key());
    for (const std::string& k : keys) {
      if (ignore.count(k) || k == "build" || k == "seed" || k == "preset" || k == "run_dir")
        continue;
      const nlohmann::json first = group[0]->config.value(k, nlohmann::json());
      for (RunInfo* r : group)
        if (r->config.value(k, nlohmann::json()) != first) differing.insert(k);
    }
    for (RunInfo* r : group) {
      r->method = preset.empty() ? "(no preset)" : preset;
      for (const std::string& k : differing)
        r->method += " " + k + "=" + value_text(r->config.value(k, nlohmann::json()));
    }
  }
  for (auto& r : runs) {
    if (r.has_point) {
      ways.insert("point.json");
    } else if (r.has_config) {
      ways.insert("config");
    } else {
      r.method = strip_seed(r.name).first;
      ways.insert("folder name");
    }
  }
  std::string out;
  for (const auto& w : ways) out += (out.empty() ? "" : " + ") + w;
  return out;
}

// the index of `task` in `tasks`, or -1
int task_index(const std::vector<std::string>& tasks, const std::string& task) {
  for (size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i] == task) return (int)i;
  return -1;
}

void summarize_method(const std::vector<RunInfo>& runs, MethodSummary* m,
                      std::vector<std::string>* warnings) {
  // the task columns: the first run's with evaluations
  for (int i : m->runs)
    if (!runs[i].evals.empty()) {
      m->tasks = runs[i].tasks;
      break;
    }
  const size_t T = m->tasks.size();
  // every evaluation step any run reached, and the seeds there
  std::set<int64_t> steps;
  for (int i : m->runs)
    for (const auto& e : runs[i].evals) steps.insert(e.env_steps);
  for (int64_t s : steps) {
    CurvePoint cp;
    cp.env_steps = s;
    std::vector<double> vals;
    std::vector<std::vector<double>> task_vals(T);
    for (int i : m->runs)
      for (const auto& e : runs[i].evals) {
        if (e.env_steps != s) continue;
        vals.push_back(e.success);
        for (size_t t = 0; t < T; ++t) {
          const int j = task_index(runs[i].tasks, m->tasks[t]);
          if (j >= 0) task_vals[t].push_back(e.task[j]);
        }
        break;
      }
    cp.success = util::mean_std(vals);
    for (auto& tv : task_vals) cp.task.push_back(util::mean_std(tv));
    m->curve.push_back(std::move(cp));
  }
  // the end: every finished run's last evaluation
  std::vector<std::vector<double>> task_final(T);
  std::set<int64_t> ends;
  for (int i : m->runs) {
    const RunInfo& r = runs[i];
    m->relaunches += r.relaunches;
    m->failed += r.state == "failed";
    m->explosions += r.explosions;
    m->masked += std::max<int64_t>(r.total_masked, 0);
    m->resets += std::max<int64_t>(r.total_resets, 0);
    if (!r.finished) continue;
    ++m->finished;
    if (r.evals.empty()) continue;
    const EvalPoint& e = r.evals.back();
    ends.insert(e.env_steps);
    m->final_values.push_back(e.success);
    for (size_t t = 0; t < T; ++t) {
      const int j = task_index(r.tasks, m->tasks[t]);
      if (j >= 0) task_final[t].push_back(e.task[j]);
    }
  }
  if (!ends.empty()) m->final_steps = *ends.rbegin();
  if (ends.size() > 1)
    warnings->push_back(util::fmt(
        "method %s: its finished runs end at %zu different env steps "
        "(%lld to %lld): the final is each one's last evaluation",
        m->name.c_str(), ends.size(), (long long)*ends.begin(), (long long)*ends.rbegin()));
  m->final = util::mean_std(m->final_values);
  for (auto& tv : task_final) m->final_task.push_back(util::mean_std(tv));
}

}  // namespace

Summary summarize(const std::vector<std::string>& sources, const SummaryOptions& opt) {
  Summary s;
  s.sources = sources;
  // the run folders, each once, in the order of the sources
  std::vector<std::string> dirs;
  std::set<std::string> seen;
  for (const auto& src : sources)
    for (const auto& d : find_run_dirs(src)) {
      std::string key = fs::weakly_canonical(d).string();
      while (key.size() > 1 && key.back() == '/') key.pop_back();
      if (seen.insert(key).second) dirs.push_back(d);
    }
  if (dirs.empty()) {
    std::string all;
    for (const auto& src : sources) all += (all.empty() ? "" : ", ") + src;
    util::fail("summarize: no run folders (with eval.csv, config.json or point.json) in %s",
               all.c_str());
  }
  for (const auto& d : dirs) s.runs.push_back(read_run(d, opt.until, &s.warnings));
  s.naming = name_methods(s.runs, opt.ignore);
  // runs of unknown length (no config, no point): finished when they went as far as the
  // furthest run of their method
  std::map<std::string, int64_t> furthest;
  for (const auto& r : s.runs) furthest[r.method] = std::max(furthest[r.method], r.reached_steps);
  for (auto& r : s.runs)
    if (!r.has_point && r.target_steps < 0 && opt.until <= 0) {
      r.finished = r.reached_steps > 0 && r.reached_steps == furthest[r.method];
      r.state = r.finished ? "finished" : "unfinished";
    }
  // the methods in the order of their first run
  for (size_t i = 0; i < s.runs.size(); ++i) {
    auto it = std::find_if(s.methods.begin(), s.methods.end(),
                           [&](const MethodSummary& m) { return m.name == s.runs[i].method; });
    if (it == s.methods.end()) {
      s.methods.emplace_back();
      s.methods.back().name = s.runs[i].method;
      it = s.methods.end() - 1;
    }
    it->runs.push_back((int)i);
  }
  for (auto& m : s.methods) summarize_method(s.runs, &m, &s.warnings);
  // the reference: asked for, else paco, else the first
  const MethodSummary* ref = nullptr;
  const std::string want = opt.reference.empty() ? "paco" : opt.reference;
  for (const auto& m : s.methods)
    if (m.name == want) ref = &m;
  if (!ref && !opt.reference.empty()) {
    std::string all;
    for (const auto& m : s.methods) all += (all.empty() ? "" : ", ") + m.name;
    util::fail("summarize: --reference %s is not a method here (the methods: %s)",
               opt.reference.c_str(), all.c_str());
  }
  if (!ref) ref = &s.methods[0];
  s.reference = ref->name;
  for (auto& m : s.methods)
    if (m.name != s.reference) m.welch = util::welch_t_test(m.final_values, ref->final_values);
  return s;
}

// ---- outputs

namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// "62.0 ± 5.3 %" (a fraction in [0, 1] as percent); one value: "62.0 %"; none: "—"
std::string pct(const util::MeanStd& m) {
  if (m.n == 0) return "—";
  if (m.n < 2) return util::fmt("%.1f %%", 100 * m.mean);
  return util::fmt("%.1f ± %.1f %%", 100 * m.mean, 100 * m.std);
}

std::string count_or_dash(int64_t v) { return v < 0 ? "—" : std::to_string(v); }

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// one plot of success (0..1) against env steps at (x0, y0), size w x h: per method its mean line
// and a band of ± one std where two or more seeds are there. series(m, point) -> (mean, std, n)
template <class F>
void curve_panel(Svg& svg, const Summary& s, double x0, double y0, double w, double h,
                 const std::string& title, double font, F series) {
  const double ml = 3.6 * font, mb = 2.6 * font, mt = title.empty() ? font : 2 * font, mr = font;
  int64_t xmax = 1;
  for (const auto& m : s.methods)
    for (const auto& p : m.curve) xmax = std::max(xmax, p.env_steps);
  auto X = [&](double st) { return x0 + ml + (w - ml - mr) * st / (double)xmax; };
  auto Y = [&](double v) { return y0 + mt + (h - mt - mb) * (1 - v); };
  if (!title.empty()) svg.text(x0 + (ml + w - mr) / 2, y0 + 1.3 * font, title, font, "middle");
  for (int i = 0; i <= 5; ++i) {
    const double v = i / 5.0;
    svg.line(X(0), Y(v), X((double)xmax), Y(v), "#dddddd");
    svg.text(X(0) - 4, Y(v) + font / 3, util::fmt("%d%%", 20 * i), font * 0.9, "end");
  }
  for (int i = 0; i <= 4; ++i) {
    const double st = xmax * i / 4.0;
    svg.text(X(st), Y(0) + 1.3 * font, util::fmt("%.3gM", st / 1e6), font * 0.9, "middle");
  }
  for (size_t mi = 0; mi < s.methods.size(); ++mi) {
    const MethodSummary& m = s.methods[mi];
    const std::string colour = category_colour((int)mi);
    std::vector<double> line, band_hi, band_lo;
    for (const auto& p : m.curve) {
      const util::MeanStd v = series(m, p);
      if (v.n == 0 || !std::isfinite(v.mean)) continue;
      line.insert(line.end(), {X((double)p.env_steps), Y(v.mean)});
      const double sd = v.n >= 2 && std::isfinite(v.std) ? v.std : 0;
      band_hi.insert(band_hi.end(), {X((double)p.env_steps), Y(std::min(1.0, v.mean + sd))});
      band_lo.insert(band_lo.end(), {X((double)p.env_steps), Y(std::max(0.0, v.mean - sd))});
    }
    if (line.empty()) continue;
    // the band: the upper edge forward, the lower edge back
    std::vector<double> poly = band_hi;
    for (size_t k = band_lo.size(); k >= 2; k -= 2)
      poly.insert(poly.end(), {band_lo[k - 2], band_lo[k - 1]});
    svg.polygon(poly.data(), (int)poly.size() / 2, colour, 0.15);
    svg.polyline(line.data(), (int)line.size() / 2, colour, 2);
  }
}

std::string legend_label(const MethodSummary& m) {
  return util::fmt("%s (%d of %zu finished)", m.name.c_str(), m.finished, m.runs.size());
}

std::string curves_svg(const Summary& s) {
  const double w = 900, h = 420, plot_w = 600, font = 12;
  Svg svg(w, h);
  curve_panel(svg, s, 0, 0, plot_w, h - 16, "mean success over seeds (band: ± 1 sample std)", font,
              [](const MethodSummary&, const CurvePoint& p) { return p.success; });
  svg.text(plot_w / 2 + 20, h - 4, "env steps", font, "middle");
  for (size_t mi = 0; mi < s.methods.size(); ++mi)
    svg.text(plot_w + 10, 40 + 1.5 * font * mi, legend_label(s.methods[mi]), font, "start",
             category_colour((int)mi));
  return svg.str();
}

std::string task_curves_svg(const Summary& s, const std::vector<std::string>& tasks) {
  const int cols = 5;
  const double pw = 260, ph = 200, font = 11;
  const int rows = ((int)tasks.size() + cols - 1) / cols;
  const double legend_h = 1.6 * font * (s.methods.size() + 1);
  Svg svg(cols * pw, rows * ph + legend_h);
  for (size_t t = 0; t < tasks.size(); ++t) {
    const std::string task = tasks[t];
    curve_panel(svg, s, (t % cols) * pw, (t / cols) * ph, pw, ph, task, font,
                [&](const MethodSummary& m, const CurvePoint& p) {
                  const int j = task_index(m.tasks, task);
                  return j >= 0 && j < (int)p.task.size() ? p.task[j] : util::MeanStd{};
                });
  }
  for (size_t mi = 0; mi < s.methods.size(); ++mi)
    svg.text(10, rows * ph + 1.6 * font * (mi + 1), legend_label(s.methods[mi]), font, "start",
             category_colour((int)mi));
  return svg.str();
}

// the tasks every method has, in the first method's order
std::vector<std::string> common_tasks(const Summary& s) {
  std::vector<std::string> out;
  for (const auto& m : s.methods) {
    if (m.tasks.empty()) continue;
    for (const auto& t : m.tasks) {
      bool everywhere = true;
      for (const auto& o : s.methods)
        everywhere = everywhere && (o.tasks.empty() || task_index(o.tasks, t) >= 0);
      if (everywhere) out.push_back(t);
    }
    break;
  }
  return out;
}

}  // namespace

nlohmann::json summary_json(const Summary& s) {
  nlohmann::json j;
  j["sources"] = s.sources;
  j["reference"] = s.reference;
  j["method_naming"] = s.naming;
  j["std"] = "sample standard deviation over seeds (divisor n - 1)";
  nlohmann::json methods = nlohmann::json::object();
  for (const auto& m : s.methods) {
    nlohmann::json e;
    e["runs"] = m.runs.size();
    e["finished"] = m.finished;
    e["failed"] = m.failed;
    e["relaunches"] = m.relaunches;
    e["final_env_steps"] = m.final_steps >= 0 ? nlohmann::json(m.final_steps) : nlohmann::json();
    e["final_n"] = m.final.n;
    e["final_mean"] = num(m.final.mean);
    e["final_std"] = num(m.final.std);
    e["final_values"] = m.final_values;
    nlohmann::json tasks = nlohmann::json::object();
    for (size_t t = 0; t < m.tasks.size() && t < m.final_task.size(); ++t)
      tasks[m.tasks[t]] = {{"mean", num(m.final_task[t].mean)},
                           {"std", num(m.final_task[t].std)},
                           {"n", m.final_task[t].n}};
    e["final_tasks"] = tasks;
    if (m.name == s.reference)
      e["welch"] = "reference";
    else
      e["welch"] = {{"t", num(m.welch.t)},
                    {"dof", num(m.welch.dof)},
                    {"p", num(m.welch.p)},
                    {"valid", m.welch.valid}};
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& p : m.curve)
      curve.push_back({{"env_steps", p.env_steps},
                       {"n", p.success.n},
                       {"mean", num(p.success.mean)},
                       {"std", num(p.success.std)}});
    e["curve"] = curve;
    e["explosions"] = m.explosions;
    e["masked_task_updates"] = m.masked;
    e["w_resets"] = m.resets;
    methods[m.name] = e;
  }
  j["methods"] = methods;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : s.runs) {
    auto opt = [](int64_t v) { return v < 0 ? nlohmann::json() : nlohmann::json(v); };
    runs.push_back(
        {{"dir", r.dir},
         {"name", r.name},
         {"method", r.method},
         {"seed", opt(r.seed)},
         {"state", r.state},
         {"reason", r.reason},
         {"finished", r.finished},
         {"relaunches", r.relaunches},
         {"target_env_steps", opt(r.target_steps)},
         {"reached_env_steps", r.reached_steps},
         {"evaluations", r.evals.size()},
         {"last_success", r.evals.empty() ? nlohmann::json() : num(r.evals.back().success)},
         {"explosions", r.has_events ? nlohmann::json(r.explosions) : nlohmann::json()},
         {"explosions_masked", r.event_masked},
         {"explosions_reset", r.event_reset},
         {"first_explosion_env_steps", opt(r.first_explosion_steps)},
         {"masked_task_updates", opt(r.total_masked)},
         {"w_resets", opt(r.total_resets)},
         {"env_faults", opt(r.env_faults)}});
  }
  j["runs"] = runs;
  j["warnings"] = s.warnings;
  return j;
}

std::string summary_markdown(const Summary& s) {
  std::string md;
  auto add = [&](const std::string& line) { md += line + "\n"; };
  add(util::fmt("# Summary of %zu runs, %zu methods\n", s.runs.size(), s.methods.size()));
  std::string src;
  for (const auto& x : s.sources) src += (src.empty() ? "`" : ", `") + x + "`";
  add("Sources: " + src + ". Methods named by " + s.naming + ".");
  add("Success: the mean over tasks of the evaluation success (deterministic actions, success at "
      "any step), as eval.csv has it. mean ± sample std (divisor n − 1) over the seeds that "
      "reached an evaluation; the end is every finished run's last evaluation. Welch's t-test: "
      "each method's final success against `" +
      s.reference +
      "` (two-sided p, "
      "Welch–Satterthwaite dof; — with fewer than two finished seeds on a side).\n");

  // the methods
  add("## Methods\n");
  add("| method | runs | finished | failed | relaunches | final env steps | final success | t | "
      "dof | p | J > ε task-updates | masked task-updates | w-resets |");
  add("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
  for (const auto& m : s.methods) {
    const bool ref = m.name == s.reference;
    auto w = [&](double v, const char* f) {
      return m.welch.valid ? util::fmt(f, v) : std::string("—");
    };
    add(util::fmt("| %s%s | %zu | %d | %d | %d | %s | %s | %s | %s | %s | %lld | %lld | %lld |",
                  md_cell(m.name).c_str(), ref ? " (reference)" : "", m.runs.size(), m.finished,
                  m.failed, m.relaunches, count_or_dash(m.final_steps).c_str(),
                  pct(m.final).c_str(), ref ? "" : w(m.welch.t, "%.3f").c_str(),
                  ref ? "" : w(m.welch.dof, "%.2f").c_str(),
                  ref ? "" : w(m.welch.p, "%.4f").c_str(), (long long)m.explosions,
                  (long long)m.masked, (long long)m.resets));
  }

  // every run
  add("\n## Runs\n");
  add("J > ε: task-updates whose maskout statistic passed the threshold (events.jsonl; counted "
      "whether or not maskout was on); masked, w-resets and env faults: the trainer's totals "
      "(train.csv).\n");
  add("| run | method | seed | state | env steps | last success | J > ε | of them masked | "
      "first J > ε at | masked task-updates | w-resets | env faults | relaunches | reason |");
  add("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
  for (const auto& r : s.runs)
    add(util::fmt(
        "| %s | %s | %s | %s | %lld | %s | %s | %s | %s | %s | %s | %s | %d | %s |",
        md_cell(r.name).c_str(), md_cell(r.method).c_str(), count_or_dash(r.seed).c_str(),
        r.state.empty() ? "—" : r.state.c_str(), (long long)r.reached_steps,
        r.evals.empty() ? "—" : util::fmt("%.1f %%", 100 * r.evals.back().success).c_str(),
        r.has_events ? std::to_string(r.explosions).c_str() : "—",
        r.has_events ? std::to_string(r.event_masked).c_str() : "—",
        count_or_dash(r.first_explosion_steps).c_str(), count_or_dash(r.total_masked).c_str(),
        count_or_dash(r.total_resets).c_str(), count_or_dash(r.env_faults).c_str(), r.relaunches,
        md_cell(r.reason).c_str()));

  // each method's curve
  for (const auto& m : s.methods) {
    add(util::fmt("\n## %s: success at every evaluation (%zu runs)\n", md_cell(m.name).c_str(),
                  m.runs.size()));
    add("| env steps | seeds | success |");
    add("|---|---|---|");
    for (const auto& p : m.curve)
      add(util::fmt("| %lld | %d%s | %s |", (long long)p.env_steps, p.success.n,
                    p.success.n < (int)m.runs.size()
                        ? util::fmt(" of %zu (fewer seeds)", m.runs.size()).c_str()
                        : "",
                    pct(p.success).c_str()));
  }

  // per task at the end, a column per method
  const std::vector<std::string> tasks = common_tasks(s);
  if (!tasks.empty()) {
    add("\n## Per task at the end (finished runs' last evaluation)\n");
    std::string head = "| task |", rule = "|---|";
    for (const auto& m : s.methods) {
      head += util::fmt(" %s (n = %d) |", md_cell(m.name).c_str(), m.final.n);
      rule += "---|";
    }
    add(head);
    add(rule);
    for (const auto& t : tasks) {
      std::string row = "| " + t + " |";
      for (const auto& m : s.methods) {
        const int j = task_index(m.tasks, t);
        row += " " + (j >= 0 && j < (int)m.final_task.size() ? pct(m.final_task[j]) : "—") + " |";
      }
      add(row);
    }
    std::string row = "| **mean** |";
    for (const auto& m : s.methods) row += " " + pct(m.final) + " |";
    add(row);
  }

  if (!s.warnings.empty()) {
    add("\n## Warnings\n");
    for (const auto& w : s.warnings) add("- " + md_cell(w));
  }
  add("\nFigures: `curves.svg` (mean success), `curves_tasks.svg` (a panel per task).");
  return md;
}

std::string write_summary(const Summary& s, const std::string& out_dir) {
  util::make_dirs(out_dir);
  const std::string md = summary_markdown(s);
  const std::string js = summary_json(s).dump(2) + "\n";
  const std::string curves = curves_svg(s);
  const std::string tasks = task_curves_svg(s, common_tasks(s));
  for (const auto& [name, text] :
       std::vector<std::pair<std::string, const std::string*>>{{"summary.md", &md},
                                                               {"summary.json", &js},
                                                               {"curves.svg", &curves},
                                                               {"curves_tasks.svg", &tasks}})
    util::write_file_atomic(out_dir + "/" + name, text->data(), text->size());
  return md;
}

}  // namespace analyse
