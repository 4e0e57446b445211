// Files and folders: atomic whole-file writes (tmp + fsync + rename + folder fsync), mkdir -p, and
// the check that an output path can be written before a long computation starts.
#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace util {

// atomic whole-file write of `n` bytes (path.tmp, fsync, rename over path, fsync the folder); a
// failed write leaves the previous file at path untouched and is a one-line util::Error
void write_file_atomic(const std::string& path, const void* data, size_t n);
// the same for data that lies in several chunks (written in order)
void write_chunks_atomic(const std::string& path,
                         const std::vector<std::pair<const void*, size_t>>& chunks);

// fail (one line naming `what` and the path) unless a result file can be written at path: its
// folder exists and is writable, and path is not a folder. Called before a long computation, so
// that a typo in --json does not cost the run.
void check_output_path(const std::string& path, const char* what);

// mkdir -p
void make_dirs(const std::string& path);
bool file_exists(const std::string& path);

}  // namespace util
