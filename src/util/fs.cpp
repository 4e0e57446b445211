// Atomic writes, folder creation and output-path checks.
#include "util/fs.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "util/error.h"

namespace util {

static void fsync_dir(const std::string& path) {
  std::string dir =
      path.substr(0, path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/'));
  if (dir.empty()) dir = ".";
  int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// write all chunks to path.tmp, fsync, rename over path, fsync the folder
void write_chunks_atomic(const std::string& path,
                         const std::vector<std::pair<const void*, size_t>>& chunks) {
  std::string tmp = path + ".tmp";
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail("%s: cannot create (%s)", tmp.c_str(), std::strerror(errno));
  for (auto& c : chunks) {
    const char* p = (const char*)c.first;
    size_t left = c.second;
    while (left > 0) {
      ssize_t w = ::write(fd, p, left);
      if (w < 0) {
        if (errno == EINTR) continue;
        int e = errno;
        // a partial file helps no one (the previous file at path is untouched)
        ::close(fd);
        ::unlink(tmp.c_str());
        fail("%s: write failed (%s)", tmp.c_str(), std::strerror(e));
      }
      p += w;
      left -= (size_t)w;
    }
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail("%s: fsync/close failed (%s)", tmp.c_str(), std::strerror(e));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail("%s: rename to %s failed (%s)", tmp.c_str(), path.c_str(), std::strerror(errno));
  fsync_dir(path);
}

void write_file_atomic(const std::string& path, const void* data, size_t n) {
  write_chunks_atomic(path, {{data, n}});
}

void check_output_path(const std::string& path, const char* what) {
  if (path.empty()) fail("%s: empty output path", what);
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    fail("%s: %s is a folder, not a file", what, path.c_str());
  // the folder the file (and its .tmp) is written in
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : path.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail("%s: cannot write %s (folder %s does not exist)", what, path.c_str(), dir.c_str());
  if (::access(dir.c_str(), W_OK) != 0)
    fail("%s: cannot write %s (folder %s is not writable)", what, path.c_str(), dir.c_str());
}

void make_dirs(const std::string& path) {
  std::string cur;
  for (size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty() && ::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
        fail("%s: cannot create folder (%s)", cur.c_str(), std::strerror(errno));
    }
    if (i < path.size()) cur.push_back(path[i]);
  }
}

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace util
