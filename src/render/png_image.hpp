#pragma once
#include <string>

namespace buoy {

// Writes RGBA pixels (top row first) as a PNG, atomically: a reader never sees half a file.
// Throws std::runtime_error naming the path.
void write_png(const std::string& path, const unsigned char* rgba, int width, int height);

}  // namespace buoy
