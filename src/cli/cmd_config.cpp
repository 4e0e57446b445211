// config --markdown: the table of every config key (key, type, default, range or choices, whether
// it may change on --resume, meaning), then the presets and the profiles with what each sets, as
// Markdown. docs/training.md embeds this output between its config-keys markers.
#include <cstdio>
#include <string>

#include <cxxopts.hpp>

#include "cli/commands.h"
#include "config/config.h"
#include "train/trainer.h"
#include "util/error.h"

namespace app {

int cmd_config(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 config", "Print the configuration tables.");
  opts.add_options()(
      "markdown", "every config key with its default, the presets and the profiles, as Markdown")(
      "h,help", "show the flags");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("config: %s", e.what());
  }
  if (!a.unmatched().empty())
    util::fail("config: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("help")) {
    std::printf("%s", opts.help().c_str());
    return 0;
  }
  if (!a.count("markdown")) util::fail("config: say what to print (--markdown)");
  // the defaults: what a run with no flags starts from
  auto s = make_setup("mt10", "paco", "paper");
  std::printf("%s", config_markdown(s->table).c_str());
  return 0;
}

}  // namespace app
