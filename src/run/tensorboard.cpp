// TensorBoard scalars: CRC-32C, TFRecord framing, hand-encoded protobuf, and a checking reader.
#include "run/tensorboard.h"

#include <unistd.h>

#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>

#include "run/logger.h"
#include "util/crc32c.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

uint32_t masked_crc32c(const void* data, size_t n) {
  uint32_t c = util::crc32c(data, n);
  return ((c >> 15) | (c << 17)) + 0xa282ead8u;
}

// ---- protobuf encoding (only the wire types we need) ----

static void put_varint(std::string& s, uint64_t v) {
  while (v >= 0x80) {
    s.push_back((char)(v | 0x80));
    v >>= 7;
  }
  s.push_back((char)v);
}
static void put_key(std::string& s, int field, int wire) {
  put_varint(s, (uint64_t)(field << 3 | wire));
}
static void put_bytes(std::string& s, int field, const std::string& b) {
  put_key(s, field, 2);
  put_varint(s, b.size());
  s += b;
}
static void put_fixed64(std::string& s, int field, double v) {
  put_key(s, field, 1);
  char b[8];
  std::memcpy(b, &v, 8);
  s.append(b, 8);
}
static void put_fixed32(std::string& s, int field, float v) {
  put_key(s, field, 5);
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

// ---- writer ----

TensorBoardWriter::~TensorBoardWriter() { close(); }

void TensorBoardWriter::open(const std::string& path) {
  close();
  path_ = path;
  f_ = std::fopen(path.c_str(), "ab");
  if (!f_) util::fail("%s: cannot open TensorBoard event file for writing", path.c_str());
  std::fseek(f_, 0, SEEK_END);
  if (std::ftell(f_) == 0) {
    std::string ev;
    put_fixed64(ev, 1, (double)std::time(nullptr));
    put_key(ev, 2, 0);
    put_varint(ev, 0);
    put_bytes(ev, 3, "brain.Event:2");
    write_record(ev);
  }
}

void TensorBoardWriter::write_record(const std::string& payload) {
  uint64_t len = payload.size();
  char head[12];
  std::memcpy(head, &len, 8);  // little-endian host (x86-64)
  uint32_t lc = masked_crc32c(head, 8);
  std::memcpy(head + 8, &lc, 4);
  uint32_t dc = masked_crc32c(payload.data(), payload.size());
  std::fwrite(head, 1, 12, f_);
  std::fwrite(payload.data(), 1, payload.size(), f_);
  std::fwrite(&dc, 1, 4, f_);
}

void TensorBoardWriter::scalar(const std::string& tag, int64_t step, float value,
                               double wall_time) {
  if (!f_) return;
  std::string val, summary, ev;
  put_bytes(val, 1, tag);
  put_fixed32(val, 2, value);
  put_bytes(summary, 1, val);
  put_fixed64(ev, 1, wall_time);
  put_key(ev, 2, 0);
  put_varint(ev, (uint64_t)step);
  put_bytes(ev, 5, summary);
  write_record(ev);
}

void TensorBoardWriter::flush() { flush_or_fail(f_, path_); }

void TensorBoardWriter::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

std::string tensorboard_file_name() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return util::fmt("events.out.tfevents.%lld.%s", (long long)std::time(nullptr), host);
}

// ---- reader ----

namespace {
// a bounds-checked protobuf reader over [p, end)
struct Pb {
  const uint8_t* p;
  const uint8_t* end;
  bool ok = true;
  uint64_t varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p >= end) return ok = false, 0;
      uint8_t b = *p++;
      v |= (uint64_t)(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    return ok = false, 0;
  }
  bool take(size_t n, const uint8_t*& out) {
    if ((size_t)(end - p) < n) return ok = false;
    out = p;
    p += n;
    return true;
  }
  // skip a field of the given wire type
  void skip(int wire) {
    const uint8_t* d;
    if (wire == 0)
      varint();
    else if (wire == 1)
      take(8, d);
    else if (wire == 5)
      take(4, d);
    else if (wire == 2)
      take(varint(), d);
    else
      ok = false;
  }
};

bool decode_value(const uint8_t* p, size_t n, TbEvent& ev) {
  Pb r{p, p + n};
  std::string tag;
  float value = 0;
  while (r.ok && r.p < r.end) {
    uint64_t key = r.varint();
    int field = (int)(key >> 3), wire = (int)(key & 7);
    const uint8_t* d;
    if (field == 1 && wire == 2) {
      uint64_t len = r.varint();
      if (r.take(len, d)) tag.assign((const char*)d, len);
    } else if (field == 2 && wire == 5) {
      if (r.take(4, d)) std::memcpy(&value, d, 4);
    } else {
      r.skip(wire);
    }
  }
  ev.tags.push_back(tag);
  ev.values.push_back(value);
  return r.ok;
}

bool decode_event(const uint8_t* p, size_t n, TbEvent& ev) {
  Pb r{p, p + n};
  while (r.ok && r.p < r.end) {
    uint64_t key = r.varint();
    int field = (int)(key >> 3), wire = (int)(key & 7);
    const uint8_t* d;
    if (field == 1 && wire == 1) {
      if (r.take(8, d)) std::memcpy(&ev.wall_time, d, 8);
    } else if (field == 2 && wire == 0) {
      ev.step = (int64_t)r.varint();
    } else if (field == 3 && wire == 2) {
      uint64_t len = r.varint();
      if (r.take(len, d)) ev.file_version.assign((const char*)d, len);
    } else if (field == 5 && wire == 2) {
      uint64_t len = r.varint();
      if (!r.take(len, d)) break;
      // Summary: repeated field 1 = Value
      Pb s{d, d + len};
      while (s.ok && s.p < s.end) {
        uint64_t k = s.varint();
        const uint8_t* vd;
        if ((k >> 3) == 1 && (k & 7) == 2) {
          uint64_t vl = s.varint();
          if (s.take(vl, vd) && !decode_value(vd, vl, ev)) return false;
        } else {
          s.skip((int)(k & 7));
        }
      }
      if (!s.ok) return false;
    } else {
      r.skip(wire);
    }
  }
  return r.ok;
}
}  // namespace

std::vector<TbEvent> read_tensorboard(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) util::fail("%s: cannot open TensorBoard event file", path.c_str());
  std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const uint8_t* base = (const uint8_t*)buf.data();
  std::vector<TbEvent> out;
  size_t off = 0;
  while (off < buf.size()) {
    if (buf.size() - off < 12)
      util::fail("%s: truncated record header at byte %zu", path.c_str(), off);
    uint64_t len;
    uint32_t lc, dc;
    std::memcpy(&len, base + off, 8);
    std::memcpy(&lc, base + off + 8, 4);
    if (lc != masked_crc32c(base + off, 8))
      util::fail("%s: bad length CRC at byte %zu", path.c_str(), off);
    if (buf.size() - off - 12 < len + 4)
      util::fail("%s: truncated record at byte %zu", path.c_str(), off);
    const uint8_t* data = base + off + 12;
    std::memcpy(&dc, data + len, 4);
    if (dc != masked_crc32c(data, len))
      util::fail("%s: bad data CRC at byte %zu", path.c_str(), off);
    TbEvent ev;
    if (!decode_event(data, len, ev))
      util::fail("%s: malformed Event protobuf at byte %zu", path.c_str(), off);
    out.push_back(std::move(ev));
    off += 12 + len + 4;
  }
  return out;
}

}  // namespace app
