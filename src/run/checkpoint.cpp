// Checkpoint container: sections, CRC-32C trailer, atomic writes, the ckpt folder.
#include "run/checkpoint.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>

#include "util/crc32c.h"
#include "util/fs.h"
#include "util/error.h"

namespace app {

static const char kMagic[8] = {'P', 'A', 'C', 'O', 'C', 'K', 'P', 'T'};
static const char kEnd[4] = {'E', 'N', 'D', '!'};

// ---- writing ----

void CheckpointWriter::add(const std::string& name, std::vector<uint8_t> data) {
  section(name).bytes() = std::move(data);
}

util::ByteWriter& CheckpointWriter::section(const std::string& name) {
  for (auto& s : sections_) PACO_CHECK(s.first != name, "checkpoint section added twice");
  sections_.emplace_back(name, util::ByteWriter());
  return sections_.back().second;
}

void CheckpointWriter::write(const std::string& path) {
  // header and per-section frames are small; section data is written from where it lies
  std::vector<std::vector<uint8_t>> frames;
  util::ByteWriter head;
  head.raw(kMagic, 8);
  head.put<uint32_t>(header.version);
  head.put<uint32_t>((uint32_t)sections_.size());
  head.put<uint64_t>(header.env_steps);
  head.put<uint64_t>(header.updates);
  head.put<uint64_t>(header.config_hash);
  frames.push_back(head.bytes());
  for (auto& s : sections_) {
    util::ByteWriter f;
    f.put<uint32_t>((uint32_t)s.first.size());
    f.raw(s.first.data(), s.first.size());
    f.put<uint64_t>((uint64_t)s.second.bytes().size());
    frames.push_back(f.bytes());
  }
  // CRC over header, frames and data, in file order
  std::vector<std::pair<const void*, size_t>> chunks;
  chunks.push_back({frames[0].data(), frames[0].size()});
  for (size_t i = 0; i < sections_.size(); ++i) {
    chunks.push_back({frames[i + 1].data(), frames[i + 1].size()});
    auto& d = sections_[i].second.bytes();
    chunks.push_back({d.data(), d.size()});
  }
  uint32_t crc = 0;
  uint64_t total = 0;
  for (auto& c : chunks) {
    crc = util::crc32c(c.first, c.second, crc);
    total += c.second;
  }
  util::ByteWriter tail;
  tail.put<uint64_t>(total);
  tail.put<uint32_t>(crc);
  tail.raw(kEnd, 4);
  chunks.push_back({tail.bytes().data(), tail.bytes().size()});
  util::write_chunks_atomic(path, chunks);
}

// ---- reading ----

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) util::fail("%s: cannot open checkpoint", path.c_str());
  std::streamoff size = in.tellg();
  in.seekg(0);
  const size_t kHead = 8 + 4 + 4 + 24, kTail = 16;
  if (size < (std::streamoff)(kHead + kTail))
    util::fail("%s: checkpoint truncated (%lld bytes)", path.c_str(), (long long)size);
  file_.resize((size_t)size);
  if (!in.read((char*)file_.data(), size)) util::fail("%s: read failed", path.c_str());
  // trailer: total length, CRC, end magic
  const uint8_t* t = file_.data() + file_.size() - kTail;
  uint64_t total;
  uint32_t crc;
  std::memcpy(&total, t, 8);
  std::memcpy(&crc, t + 8, 4);
  if (std::memcmp(file_.data(), kMagic, 8) != 0)
    util::fail("%s: not a paco_mt10 checkpoint (bad magic)", path.c_str());
  if (std::memcmp(t + 12, kEnd, 4) != 0 || total != file_.size() - kTail)
    util::fail("%s: checkpoint truncated or incomplete (no valid trailer)", path.c_str());
  if (util::crc32c(file_.data(), total) != crc)
    util::fail("%s: checkpoint corrupted (CRC-32C mismatch)", path.c_str());
  // header and section table
  util::ByteReader r(file_.data() + 8, total - 8, path);
  header.version = r.get<uint32_t>();
  if (header.version != kCheckpointVersion)
    util::fail("checkpoint %s was written by format version %u; this build reads %u", path.c_str(),
               header.version, kCheckpointVersion);
  uint32_t count = r.get<uint32_t>();
  header.env_steps = r.get<uint64_t>();
  header.updates = r.get<uint64_t>();
  header.config_hash = r.get<uint64_t>();
  size_t at = kHead;
  for (uint32_t i = 0; i < count; ++i) {
    util::ByteReader f(file_.data() + at, total - at, path);
    uint32_t nl = f.get<uint32_t>();
    if (nl > 256 || at + 4 + nl + 8 > total) util::fail("%s: bad section table", path.c_str());
    std::string name((const char*)file_.data() + at + 4, nl);
    uint64_t len;
    std::memcpy(&len, file_.data() + at + 4 + nl, 8);
    size_t data_at = at + 4 + nl + 8;
    if (len > total - data_at) util::fail("%s: bad section length", path.c_str());
    spans_.push_back({name, data_at, (size_t)len});
    at = data_at + len;
  }
  if (at != total) util::fail("%s: bytes after the last section", path.c_str());
}

bool CheckpointReader::has(const std::string& name) const {
  for (auto& s : spans_)
    if (s.name == name) return true;
  return false;
}

util::ByteReader CheckpointReader::section(const std::string& name) const {
  for (auto& s : spans_)
    if (s.name == name)
      return util::ByteReader(file_.data() + s.at, s.len, path_ + " [" + name + "]");
  util::fail("%s: checkpoint has no section '%s'", path_.c_str(), name.c_str());
}

std::string CheckpointReader::section_bytes(const std::string& name) const {
  for (auto& s : spans_)
    if (s.name == name) return std::string((const char*)file_.data() + s.at, s.len);
  util::fail("%s: checkpoint has no section '%s'", path_.c_str(), name.c_str());
}

std::vector<std::string> CheckpointReader::names() const {
  std::vector<std::string> n;
  for (auto& s : spans_) n.push_back(s.name);
  return n;
}

uint32_t checkpoint_version(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[12] = {0};
  if (!in.read(head, sizeof head) || std::memcmp(head, kMagic, 8) != 0) return 0;
  uint32_t version;
  std::memcpy(&version, head + 8, 4);
  return version;
}

// ---- folder ----

std::string checkpoint_name(uint64_t env_steps) {
  return util::fmt("ckpt-%012llu.bin", (unsigned long long)env_steps);
}

void write_latest(const std::string& dir, const std::string& name) {
  std::string text = name + "\n";
  util::write_file_atomic(dir + "/latest", text.data(), text.size());
}

std::string read_latest(const std::string& dir) {
  std::ifstream in(dir + "/latest");
  if (!in) return "";
  std::string name;
  std::getline(in, name);
  if (name.empty() || name.find('/') != std::string::npos)
    util::fail("%s/latest: expected the name of a checkpoint file", dir.c_str());
  return dir + "/" + name;
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    std::string n = e->d_name;
    if (n.size() > 9 && n.compare(0, 5, "ckpt-") == 0 && n.compare(n.size() - 4, 4, ".bin") == 0)
      out.push_back(n);
  }
  closedir(d);
  std::sort(out.begin(), out.end());
  for (auto& n : out) n = dir + "/" + n;
  return out;
}

void prune_checkpoints(const std::string& dir, int keep) {
  std::vector<std::string> all = list_checkpoints(dir);
  std::string latest = read_latest(dir);
  int n = (int)all.size();
  for (int i = 0; i < n - keep; ++i)
    if (all[i] != latest) std::remove(all[i].c_str());
}

}  // namespace app
