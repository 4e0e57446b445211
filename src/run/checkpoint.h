// The checkpoint container: one binary file of named sections, checked by CRC-32C.
// Layout (little-endian):
//   header: magic "PACOCKPT" (8), u32 version, u32 section count, u64 env_steps, u64 updates,
//           u64 config hash
//   per section: u32 name length, name bytes, u64 data length, data bytes
//   trailer: u64 total length of everything before the trailer, u32 CRC-32C of it, magic "END!"
// Written atomically: DIR/ckpt-<env_steps>.bin.tmp, fsync, rename to ckpt-<env_steps>.bin, fsync
// the folder, then DIR/latest (a text file holding the file name) is replaced the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "util/bytes.h"

namespace app {

// the format this build writes and reads (2: the agent's, replay's and envs' sections through
// util::ByteWriter; every section present). Older files are refused in one line.
constexpr uint32_t kCheckpointVersion = 2;

// the header values of a checkpoint
struct CheckpointHeader {
  uint32_t version = kCheckpointVersion;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t config_hash = 0;
};

// builds a checkpoint in memory section by section, then writes it atomically
class CheckpointWriter {
 public:
  CheckpointHeader header;
  // add a section (the name must be unique)
  void add(const std::string& name, std::vector<uint8_t> data);
  util::ByteWriter& section(const std::string& name);  // add an empty section and fill it in place
  // write atomically to `path` (via path.tmp + fsync + rename + folder fsync)
  void write(const std::string& path);

 private:
  std::vector<std::pair<std::string, util::ByteWriter>> sections_;
};

// a loaded, verified checkpoint
class CheckpointReader {
 public:
  // read and verify the whole file; a truncated or corrupted file is a one-line util::Error
  explicit CheckpointReader(const std::string& path);
  CheckpointHeader header;
  bool has(const std::string& name) const;
  util::ByteReader section(const std::string& name) const;   // fails if missing
  std::string section_bytes(const std::string& name) const;  // a section's raw bytes
  std::vector<std::string> names() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<uint8_t> file_;
  struct Span {
    std::string name;
    size_t at, len;
  };
  std::vector<Span> spans_;
};

// the format version in a checkpoint's header, read without verifying the file (0 if it is not
// a checkpoint)
uint32_t checkpoint_version(const std::string& path);

// ---- the checkpoint folder RUN/ckpt ----

// file name for a step: ckpt-000001500000.bin (zero-padded so names sort by step)
std::string checkpoint_name(uint64_t env_steps);
// atomically point DIR/latest at `name`
void write_latest(const std::string& dir, const std::string& name);
// the path DIR/latest points at ("" if there is no latest file)
std::string read_latest(const std::string& dir);
// every ckpt-*.bin in DIR, sorted by step (oldest first)
std::vector<std::string> list_checkpoints(const std::string& dir);
// delete all but the newest `keep` checkpoints (never the one `latest` names)
void prune_checkpoints(const std::string& dir, int keep);

}  // namespace app
