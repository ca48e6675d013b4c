// Movies from numbered pictures, encoded by ffmpeg (the Debian package
// ffmpeg; scripts/setup.sh installs it), for `caldem render --movie` and the
// `render: movie:` key of a run: MP4 (H.264, yuv420p, even frame sizes) or,
// for small movies, an animated GIF with a palette made from its frames.
#pragma once

#include <string>
#include <vector>

namespace caldem::app {

// "mp4" or "gif" from the file's extension, or "" for any other.
std::string movie_format_of(const std::string& file);

// Encodes the PNG frames in order at `fps` into `out` (written to a
// temporary name and renamed, so an earlier file is never left half-written).
// Throws std::runtime_error with ffmpeg's message, or when ffmpeg is missing.
void encode_movie(const std::vector<std::string>& frames, const std::string& out, double fps,
                  const std::string& format);

// The snapshots of one view in a run directory (snapshots/<view>_<index>.png,
// scenes/run_pictures.h), in the order of their index.
std::vector<std::string> snapshot_frames(const std::string& run_dir, const std::string& view);

}  // namespace caldem::app
