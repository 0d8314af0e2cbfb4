#include "base/read_file.hpp"

#include <fstream>
#include <sstream>

namespace buoy {

bool read_file(const std::string& path, std::string& bytes) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::stringstream text;
    text << in.rdbuf();
    bytes = text.str();
    return true;
}

}  // namespace buoy
