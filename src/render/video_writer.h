// Where rendered frames go: an H.264 MP4 or a GIF through Debian's ffmpeg program (raw RGB frames
// on a pipe), or a folder of PNG files written here (zlib-compressed where the build has zlib,
// else stored uncompressed in deflate's stored blocks).
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace render {

enum class VideoFormat { mp4, gif, png_dir };

// from an output path: "*.mp4", "*.gif", or a folder ("DIR/" or an existing folder) of PNGs;
// anything else is a one-line util::Error
VideoFormat video_format(const std::string& out);

// the ffmpeg program: $PACO_FFMPEG if set, else "ffmpeg" on the PATH; "" when not found
std::string find_ffmpeg();

// one PNG file of an RGB image (height, width, 3), top row first; util::Error if not written
void write_png(const std::string& path, const uint8_t* rgb, int width, int height);
// the width and height a PNG file's header states; false when it is not a PNG
bool png_size(const std::string& path, int* width, int* height);

class VideoWriter {
 public:
  // frames of width x height at fps frames per second to `out` (see video_format); a missing
  // ffmpeg or an output folder that does not exist is a one-line util::Error, now
  VideoWriter(const std::string& out, int width, int height, int fps);
  ~VideoWriter();  // closes without checking (call close() to learn whether it worked)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // one frame (height, width, 3), top row first
  void add_frame(const uint8_t* rgb);
  // finish the file: waits for ffmpeg; its failure is a one-line util::Error (its last line)
  void close();
  int frames() const { return frames_; }
  VideoFormat format() const { return format_; }

 private:
  void abandon();
  std::string out_;
  VideoFormat format_;
  int width_, height_, frames_ = 0;
  int pipe_fd_ = -1;      // ffmpeg's stdin
  pid_t pid_ = -1;        // ffmpeg
  std::string log_path_;  // ffmpeg's stderr
};

}  // namespace render
