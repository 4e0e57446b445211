// The peers that bench env / bench update run beside us (run/peers/): Python scripts started as
// child processes, in the peers' venv (<repo>/.venv-peers, made by run/peers/setup.sh) or under
// Debian's /usr/bin/python3 (the PyTorch 1.13 update peer).
#pragma once
#include <string>
#include <vector>

namespace app {

// <repo>/.venv-peers/bin/python; a missing venv is a one-line error naming setup.sh
std::string peers_python();
// <repo>/run/peers/NAME
std::string peers_script(const std::string& name);

// what a peer's RESULT line said
struct PeerResult {
  bool ok = false;
  double value = 0;       // the rate named by the key
  int threads = 0;        // its threads= field (0 when absent)
  std::string last_line;  // the last output line (why it failed)
};
// run a shell command, read its output and parse the last line that starts with "RESULT" for
// `key`=VALUE and threads=N
PeerResult run_peer_command(const std::string& command, const std::string& key);

// a comma-separated list, empty items dropped
std::vector<std::string> split_commas(const std::string& s);

}  // namespace app
