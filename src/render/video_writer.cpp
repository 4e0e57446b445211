// Video and PNG output of rendered frames.
#include "render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#ifdef PACO_HAVE_ZLIB
#include <zlib.h>
#endif

#include "util/error.h"

extern char** environ;

namespace render {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_dir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// the folder part of a path ("." for a bare name)
std::string parent_of(const std::string& p) {
  const size_t k = p.find_last_of('/');
  if (k == std::string::npos) return ".";
  return k == 0 ? "/" : p.substr(0, k);
}

// mkdir -p
void make_folder(const std::string& dir) {
  std::string cur;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!cur.empty() && !is_dir(cur) && mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST)
        util::fail("render: cannot make folder %s: %s", cur.c_str(), std::strerror(errno));
    }
    if (i < dir.size()) cur += dir[i];
  }
}

//---- PNG: chunks with CRC-32, image data as zlib stream ----

uint32_t crc32_update(uint32_t crc, const uint8_t* p, size_t n) {
  static uint32_t table[256];
  static bool ready = false;
  if (!ready) {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    ready = true;
  }
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back((uint8_t)(v >> s));
}

void put_chunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
  put_u32(out, (uint32_t)data.size());
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put_u32(out, crc32_update(0, out.data() + start, out.size() - start));
}

// a zlib stream of `raw`: compressed with zlib where built with it, else deflate stored blocks
std::vector<uint8_t> zlib_stream(const std::vector<uint8_t>& raw) {
#ifdef PACO_HAVE_ZLIB
  uLongf n = compressBound((uLong)raw.size());
  std::vector<uint8_t> z(n);
  if (compress2(z.data(), &n, raw.data(), (uLong)raw.size(), 6) != Z_OK)
    util::fail("render: zlib could not compress a PNG frame");
  z.resize(n);
  return z;
#else
  std::vector<uint8_t> z = {0x78, 0x01};  // deflate, 32K window, no preset dictionary
  size_t at = 0;
  do {
    const size_t len = std::min<size_t>(65535, raw.size() - at);
    z.push_back(at + len == raw.size() ? 1 : 0);  // BFINAL, BTYPE = 00 (stored)
    z.push_back((uint8_t)(len & 0xFF));
    z.push_back((uint8_t)(len >> 8));
    z.push_back((uint8_t)(~len & 0xFF));
    z.push_back((uint8_t)((~len >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + at, raw.begin() + at + len);
    at += len;
  } while (at < raw.size());
  // Adler-32 of the uncompressed bytes
  uint32_t a = 1, b = 0;
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  put_u32(z, (b << 16) | a);
  return z;
#endif
}

}  // namespace

VideoFormat video_format(const std::string& out) {
  if (ends_with(out, ".mp4")) return VideoFormat::mp4;
  if (ends_with(out, ".gif")) return VideoFormat::gif;
  if (ends_with(out, "/") || is_dir(out)) return VideoFormat::png_dir;
  util::fail("render: --out '%s' must end in .mp4, .gif or / (a folder of PNG frames)",
             out.c_str());
}

std::string find_ffmpeg() {
  if (const char* e = std::getenv("PACO_FFMPEG")) return access(e, X_OK) == 0 ? e : "";
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= p.size()) {
    size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    const std::string cand = (end > start ? p.substr(start, end - start) : ".") + "/ffmpeg";
    if (access(cand.c_str(), X_OK) == 0) return cand;
    start = end + 1;
  }
  return "";
}

void write_png(const std::string& path, const uint8_t* rgb, int width, int height) {
  // each row: filter byte 0 (none) + RGB
  const size_t row = (size_t)width * 3;
  std::vector<uint8_t> raw;
  raw.reserve((row + 1) * height);
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb + y * row, rgb + (y + 1) * row);
  }
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  put_u32(ihdr, (uint32_t)width);
  put_u32(ihdr, (uint32_t)height);
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, truecolour, deflate, no filter/interlace
  put_chunk(out, "IHDR", ihdr);
  put_chunk(out, "IDAT", zlib_stream(raw));
  put_chunk(out, "IEND", {});
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) util::fail("render: cannot write %s: %s", path.c_str(), std::strerror(errno));
  const bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  if (std::fclose(f) != 0 || !ok) util::fail("render: could not write all of %s", path.c_str());
}

bool png_size(const std::string& path, int* width, int* height) {
  std::ifstream in(path, std::ios::binary);
  uint8_t h[24];
  if (!in.read((char*)h, sizeof h)) return false;
  if (h[0] != 0x89 || h[1] != 'P' || h[2] != 'N' || h[3] != 'G' || std::memcmp(h + 12, "IHDR", 4))
    return false;
  auto u32 = [&](int at) {
    return (uint32_t)h[at] << 24 | (uint32_t)h[at + 1] << 16 | (uint32_t)h[at + 2] << 8 | h[at + 3];
  };
  *width = (int)u32(16);
  *height = (int)u32(20);
  return true;
}

VideoWriter::VideoWriter(const std::string& out, int width, int height, int fps)
    : out_(out), format_(video_format(out)), width_(width), height_(height) {
  if (format_ == VideoFormat::png_dir) {
    make_folder(out);
    return;
  }
  const std::string dir = parent_of(out);
  if (!is_dir(dir)) util::fail("render: cannot write %s: no folder %s", out.c_str(), dir.c_str());
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    util::fail(
        "render: %s output needs the ffmpeg program (Debian package ffmpeg)%s; or write "
        "PNG frames with --out DIR/",
        format_ == VideoFormat::mp4 ? "MP4" : "GIF",
        std::getenv("PACO_FFMPEG") ? " ($PACO_FFMPEG is not an executable)" : "");
  // ffmpeg's arguments: raw RGB frames in, H.264 (even sizes, yuv420p) or a palette GIF out
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {
      ffmpeg,       "-hide_banner",      "-loglevel", "error", "-nostdin",    "-y",
      "-f",         "rawvideo",          "-pix_fmt",  "rgb24", "-video_size", size,
      "-framerate", std::to_string(fps), "-i",        "pipe:0"};
  if (format_ == VideoFormat::mp4) {
    for (const char* a : {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset",
                          "medium", "-crf", "23", "-pix_fmt", "yuv420p", "-movflags", "+faststart"})
      args.push_back(a);
  } else {
    for (const char* a :
         {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse", "-loop", "0"})
      args.push_back(a);
  }
  args.push_back(out);

  // stdin from a pipe, stderr to a log file we read if it fails
  char log_template[] = "/tmp/paco_ffmpeg_XXXXXX";
  const int log_fd = mkstemp(log_template);
  if (log_fd < 0) util::fail("render: cannot make a temporary file for ffmpeg's messages");
  log_path_ = log_template;
  int fds[2];
  if (pipe(fds) != 0) util::fail("render: cannot make a pipe to ffmpeg");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  posix_spawn_file_actions_adddup2(&fa, log_fd, 2);
  posix_spawn_file_actions_adddup2(&fa, log_fd, 1);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  ::close(log_fd);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    util::fail("render: cannot start %s: %s", ffmpeg.c_str(), std::strerror(rc));
  }
  pipe_fd_ = fds[1];
  fcntl(pipe_fd_, F_SETFD, FD_CLOEXEC);
}

void VideoWriter::add_frame(const uint8_t* rgb) {
  if (format_ == VideoFormat::png_dir) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", frames_);
    write_png(out_ + (ends_with(out_, "/") ? "" : "/") + name, rgb, width_, height_);
    ++frames_;
    return;
  }
  if (pipe_fd_ < 0) util::fail("render: %s is already closed", out_.c_str());
  // a frame to ffmpeg; a broken pipe (ffmpeg quit) is an error, not a signal
  const size_t n = (size_t)width_ * height_ * 3;
  size_t done = 0;
  struct sigaction ignore = {}, old = {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old);
  while (done < n) {
    const ssize_t w = ::write(pipe_fd_, rgb + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  sigaction(SIGPIPE, &old, nullptr);
  if (done < n) close();  // reports ffmpeg's own message
  ++frames_;
}

void VideoWriter::close() {
  if (pipe_fd_ < 0 && pid_ < 0) return;
  if (pipe_fd_ >= 0) ::close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
  pid_ = -1;
  // ffmpeg's last message line, for the error
  std::string last;
  {
    std::ifstream in(log_path_);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) last = line;
  }
  std::remove(log_path_.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    util::fail("render: ffmpeg could not write %s: %s", out_.c_str(),
               last.empty() ? "no message" : last.c_str());
}

void VideoWriter::abandon() {
  if (pipe_fd_ >= 0) ::close(pipe_fd_);
  pipe_fd_ = -1;
  if (pid_ > 0) {
    int status;
    waitpid(pid_, &status, 0);
  }
  pid_ = -1;
  if (!log_path_.empty()) std::remove(log_path_.c_str());
}

VideoWriter::~VideoWriter() { abandon(); }

}  // namespace render
