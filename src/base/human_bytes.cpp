#include "base/human_bytes.hpp"

#include <cmath>
#include <cstdio>

namespace buoy {

std::string human_bytes(double b) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (b >= 1024.0 && u < 6) b /= 1024.0, ++u;
    char buf[40];
    std::snprintf(buf, sizeof buf, b == std::floor(b) ? "%.0f %s" : "%.1f %s", b, units[u]);
    return buf;
}

}  // namespace buoy
