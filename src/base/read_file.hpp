#pragma once
#include <string>

namespace buoy {

// The whole file into `bytes`; false (bytes untouched) when it cannot be opened.
bool read_file(const std::string& path, std::string& bytes);

}  // namespace buoy
