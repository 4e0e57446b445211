// The safetensors file format (as used by Hugging Face and numpy/PyTorch loaders): an 8-byte
// little-endian header length, a JSON header naming every tensor's dtype, shape and byte range
// (plus a "__metadata__" object of strings), then the raw little-endian data. Written atomically;
// the reader verifies every range (for tests and round trips).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace app {

struct Tensor {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> data;  // float32, row-major; size = product of shape
};

// write tensors (names unique) and string metadata to path; a bad shape is a util::Error
void write_safetensors(const std::string& path, const std::vector<Tensor>& tensors,
                       const std::map<std::string, std::string>& metadata);

// read back a file written by write_safetensors (float32 tensors only); any inconsistency (short
// file, bad header, overlapping or out-of-range data) is a one-line util::Error naming the file
struct SafetensorsFile {
  std::vector<Tensor> tensors;  // in file order of their data
  std::map<std::string, std::string> metadata;
  const Tensor* find(const std::string& name) const;
};
SafetensorsFile read_safetensors(const std::string& path);

}  // namespace app
