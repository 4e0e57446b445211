// safetensors writer and checking reader.
#include "run/safetensors.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "util/error.h"
#include "util/fs.h"

namespace app {

void write_safetensors(const std::string& path, const std::vector<Tensor>& tensors,
                       const std::map<std::string, std::string>& metadata) {
  // the header: every tensor's byte range in the data block, in the given order
  nlohmann::json header = nlohmann::json::object();
  if (!metadata.empty()) header["__metadata__"] = metadata;
  uint64_t at = 0;
  for (const Tensor& t : tensors) {
    int64_t n = 1;
    for (int64_t d : t.shape) {
      if (d < 0) util::fail("safetensors: tensor '%s' has a negative dimension", t.name.c_str());
      n *= d;
    }
    if (n != (int64_t)t.data.size())
      util::fail("safetensors: tensor '%s' has %zu values for a shape of %lld", t.name.c_str(),
                 t.data.size(), (long long)n);
    if (header.contains(t.name)) util::fail("safetensors: tensor '%s' twice", t.name.c_str());
    const uint64_t bytes = (uint64_t)n * sizeof(float);
    header[t.name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {at, at + bytes}}};
    at += bytes;
  }
  std::string text = header.dump();
  // pad the header with spaces so the data starts 8-byte aligned
  while ((8 + text.size()) % 8) text.push_back(' ');
  std::vector<std::pair<const void*, size_t>> chunks;
  const uint64_t len = text.size();
  uint8_t len_le[8];
  for (int i = 0; i < 8; ++i) len_le[i] = (uint8_t)(len >> (8 * i));
  chunks.push_back({len_le, 8});
  chunks.push_back({text.data(), text.size()});
  for (const Tensor& t : tensors) chunks.push_back({t.data.data(), t.data.size() * sizeof(float)});
  util::write_chunks_atomic(path, chunks);
}

const Tensor* SafetensorsFile::find(const std::string& name) const {
  for (const Tensor& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

SafetensorsFile read_safetensors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) util::fail("%s: cannot read", path.c_str());
  const std::vector<char> file((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  if (file.size() < 8) util::fail("%s: too short for a safetensors file", path.c_str());
  uint64_t len = 0;
  for (int i = 0; i < 8; ++i) len |= (uint64_t)(uint8_t)file[i] << (8 * i);
  if (len > file.size() - 8)
    util::fail("%s: header length %llu past the end", path.c_str(), (unsigned long long)len);
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(file.begin() + 8, file.begin() + 8 + (long)len);
  } catch (const nlohmann::json::exception&) {
    util::fail("%s: header is not valid JSON", path.c_str());
  }
  SafetensorsFile out;
  const size_t data0 = 8 + len, data_len = file.size() - data0;
  std::vector<std::pair<uint64_t, uint64_t>> ranges;
  try {
    for (auto it = header.begin(); it != header.end(); ++it) {
      if (it.key() == "__metadata__") {
        for (auto m = it->begin(); m != it->end(); ++m)
          out.metadata[m.key()] = m->get<std::string>();
        continue;
      }
      Tensor t;
      t.name = it.key();
      if ((*it).at("dtype").get<std::string>() != "F32")
        util::fail("%s: tensor '%s' is not F32", path.c_str(), t.name.c_str());
      t.shape = (*it).at("shape").get<std::vector<int64_t>>();
      const uint64_t b = (*it).at("data_offsets").at(0).get<uint64_t>();
      const uint64_t e = (*it).at("data_offsets").at(1).get<uint64_t>();
      int64_t n = 1;
      for (int64_t d : t.shape) n *= d;
      if (e < b || e > data_len || e - b != (uint64_t)n * sizeof(float))
        util::fail("%s: tensor '%s' has a bad byte range", path.c_str(), t.name.c_str());
      t.data.resize((size_t)n);
      if (n) std::memcpy(t.data.data(), file.data() + data0 + b, (size_t)(e - b));
      ranges.push_back({b, e});
      out.tensors.push_back(std::move(t));
    }
  } catch (const nlohmann::json::exception& e) {
    util::fail("%s: malformed header (%s)", path.c_str(), e.what());
  }
  // the ranges must not overlap
  std::sort(ranges.begin(), ranges.end());
  for (size_t i = 1; i < ranges.size(); ++i)
    if (ranges[i].first < ranges[i - 1].second)
      util::fail("%s: tensors' data overlap", path.c_str());
  // tensors in the order of their data
  std::sort(out.tensors.begin(), out.tensors.end(), [&](const Tensor& a, const Tensor& b) {
    const auto& ha = header[a.name]["data_offsets"][0];
    const auto& hb = header[b.name]["data_offsets"][0];
    return ha.get<uint64_t>() < hb.get<uint64_t>();
  });
  return out;
}

}  // namespace app
