// Outputs are written to a temporary name beside the target and renamed over
// it, so a reader never sees half a file and a failed run never corrupts what
// an earlier run wrote.
#pragma once

#include <string>

namespace caldem {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& content);

// Creates the directory (and parents); throws naming the path on failure.
void ensure_directory(const std::string& path);

}  // namespace caldem
