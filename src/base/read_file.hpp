#pragma once
#include <cstddef>
#include <string>

namespace buoy {

enum class ReadFile { ok, cannot_open, too_large };

// The whole file into `bytes`, reading at most `max_bytes` of it (a device such as /dev/zero
// never ends): too_large, with `bytes` cleared, when the file holds more; cannot_open when it
// cannot be opened (bytes untouched).
ReadFile read_file(const std::string& path, std::string& bytes, size_t max_bytes);

}  // namespace buoy
