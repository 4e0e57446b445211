#include "bench/peers.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "util/error.h"

namespace app {

std::string peers_python() {
  const std::string py = std::string(PACO_SOURCE_DIR) + "/.venv-peers/bin/python";
  if (access(py.c_str(), X_OK) != 0)
    util::fail("peers: no venv at %s/.venv-peers (make it with run/peers/setup.sh)",
               PACO_SOURCE_DIR);
  return py;
}

std::string peers_script(const std::string& name) {
  return std::string(PACO_SOURCE_DIR) + "/run/peers/" + name;
}

PeerResult run_peer_command(const std::string& command, const std::string& key) {
  PeerResult r;
  FILE* f = popen((command + " 2>&1").c_str(), "r");
  if (!f) return r;
  char line[4096];
  const std::string want = key + "=";
  while (std::fgets(line, sizeof(line), f)) {
    size_t n = std::strlen(line);
    while (n && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = 0;
    if (n) r.last_line = line;
    if (std::strncmp(line, "RESULT", 6) != 0) continue;
    const char* v = std::strstr(line, want.c_str());
    if (!v) continue;
    r.value = std::atof(v + want.size());
    r.ok = r.value > 0;
    const char* t = std::strstr(line, " threads=");
    r.threads = t ? std::atoi(t + 9) : 0;
  }
  pclose(f);
  return r;
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace app
