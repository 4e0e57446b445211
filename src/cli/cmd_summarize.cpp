// summarize SOURCE... [--reference METHOD] [--out DIR] [--until N]: the tables, tests and curves of
// many runs (a sweep folder, a folder of run folders, or run folders given one by one), grouped
// into methods (src/analyse/summary.h says how).
#include <cstdio>
#include <string>
#include <vector>

#include <cxxopts.hpp>

#include "analyse/summary.h"
#include "cli/commands.h"
#include "config/config.h"
#include "train/trainer.h"
#include "util/error.h"

namespace app {

int cmd_summarize(int argc, char** argv) {
  cxxopts::Options opts(
      "paco_mt10 summarize",
      "Summaries of many runs: SOURCE is a sweep folder (SWEEP/runs/<point>/), a folder of run "
      "folders or a run folder (several may be given). Writes summary.md, summary.json, "
      "curves.svg and curves_tasks.svg.");
  opts.add_options()("sources", "sweep or run folders", cxxopts::value<std::vector<std::string>>())(
      "reference",
      "the method the others are t-tested against (default: paco if present, "
      "else the first)",
      cxxopts::value<std::string>())("out", "output folder (default: FIRST_SOURCE/summary)",
                                     cxxopts::value<std::string>())(
      "until",
      "ignore evaluations and events after this env step (compare runs of different "
      "lengths at a common step); a run that reached it counts as finished",
      cxxopts::value<int64_t>())("h,help", "show the flags");
  opts.parse_positional({"sources"});
  opts.positional_help("SOURCE...");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("summarize: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("summarize: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (!a.count("sources")) util::fail("summarize: give a sweep folder or run folders");
  const auto sources = a["sources"].as<std::vector<std::string>>();
  analyse::SummaryOptions o;
  if (a.count("reference")) o.reference = a["reference"].as<std::string>();
  if (a.count("until")) {
    o.until = a["until"].as<int64_t>();
    if (o.until <= 0) util::fail("summarize: --until must be > 0 (got %lld)", (long long)o.until);
  }
  // settings that may change on --resume do not tell methods apart
  auto setup = make_setup("mt10", "paco", "paper");
  for (const auto& f : setup->table.fields())
    if (f.run_control) o.ignore.insert(f.key);
  std::string out = sources[0];
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  out += "/summary";
  if (a.count("out")) out = a["out"].as<std::string>();
  const analyse::Summary s = analyse::summarize(sources, o);
  analyse::write_summary(s, out);
  for (const auto& w : s.warnings) std::fprintf(stderr, "paco_mt10: warning: %s\n", w.c_str());
  // the methods in short on stdout
  std::printf("summarize: %zu runs, %zu methods (named by %s), reference %s\n", s.runs.size(),
              s.methods.size(), s.naming.c_str(), s.reference.c_str());
  for (const auto& m : s.methods) {
    std::string line =
        util::fmt("  %-28s %zu runs, %d finished", m.name.c_str(), m.runs.size(), m.finished);
    if (m.final.n > 0)
      line += util::fmt(", final %.1f", 100 * m.final.mean) +
              (m.final.n > 1 ? util::fmt(" ± %.1f %%", 100 * m.final.std) : std::string(" %")) +
              util::fmt(" at %lld env steps", (long long)m.final_steps);
    if (m.welch.valid) line += util::fmt(" (t %.2f, p %.3f)", m.welch.t, m.welch.p);
    std::printf("%s\n", line.c_str());
  }
  std::printf("wrote %s/summary.md, summary.json, curves.svg, curves_tasks.svg\n", out.c_str());
  return 0;
}

}  // namespace app
