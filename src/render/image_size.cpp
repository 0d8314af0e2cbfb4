#include "render/image_size.hpp"

#include <cstdio>

namespace buoy {

std::optional<std::string> parse_image_size(const std::string& option, const std::string& text,
                                            int min_side, int max_side, int& width, int& height) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < min_side || h < min_side ||
        w > max_side || h > max_side)
        return option + ": '" + text + "' is not WIDTHxHEIGHT between " + std::to_string(min_side) +
               " and " + std::to_string(max_side);
    width = w;
    height = h;
    return std::nullopt;
}

}  // namespace buoy
