#pragma once
// "WIDTHxHEIGHT" as the command line gives an image or window size.
#include <optional>
#include <string>

namespace buoy {

// Reads `text` into width and height, each within [min_side, max_side]; otherwise returns the
// one-line error, naming `option` and the value.
std::optional<std::string> parse_image_size(const std::string& option, const std::string& text,
                                            int min_side, int max_side, int& width, int& height);

}  // namespace buoy
