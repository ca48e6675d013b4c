// PNG files of rendered pictures through libpng, tuned for snapshots: one
// cheap row filter (Sub, which suits the long runs of one colour of a
// picture on a white background) and a low zlib level, where vtkPNGWriter
// tries all five filters on every row at level 5 (docs/rendering.md: 98 ms
// against 30 ms of CPU for a 1600 x 1000 picture, 13 % larger). Written to a
// temporary name and renamed into place, so a reader never sees half a file.
// A PngQueue encodes and writes on a thread of its own, so the caller (a run
// between two steps) waits only for the copy of the pixels.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

class vtkRenderWindow;

namespace caldem::scenes {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // rows bottom-up, as OpenGL reads them, 3 bytes a pixel
};

// The window's current frame (its back buffer, as just drawn), without drawing it again.
RgbImage read_window(vtkRenderWindow* window);

// Encodes and writes atomically; throws std::runtime_error naming the file.
void write_png(const RgbImage& image, const std::string& path);
// The bytes of the PNG (for measurements).
std::vector<uint8_t> encode_png(const RgbImage& image);

class PngQueue {
 public:
  PngQueue();
  ~PngQueue();  // writes what is queued
  PngQueue(const PngQueue&) = delete;
  PngQueue& operator=(const PngQueue&) = delete;
  void write(RgbImage image, std::string path);
  // Waits until every queued picture is written; throws the first error.
  void flush();
  // Throws the first error of a picture written so far, without waiting.
  void check();

 private:
  struct Job {
    RgbImage image;
    std::string path;
  };
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  bool busy_ = false, stop_ = false;
  std::string error_;
  std::thread worker_;
  void run();
};

}  // namespace caldem::scenes
