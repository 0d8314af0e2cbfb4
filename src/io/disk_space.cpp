#include "io/disk_space.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "base/human_bytes.hpp"

namespace buoy {

double free_disk_bytes(const std::string& folder) {
    std::error_code ec;
    const std::filesystem::space_info space = std::filesystem::space(folder, ec);
    if (ec || space.available == std::uintmax_t(-1)) return -1.0;
    return double(space.available);
}

std::string disk_space_warning(const std::string& folder, double frames, double bytes_per_frame,
                               double fps, double free_bytes) {
    const double need = frames * bytes_per_frame;
    if (!(free_bytes >= 0.0) || need <= free_bytes) return "";
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s: the run's frames need about %s (%.0f more frames of up to %s at "
                  "output.fps %g), more than the %s free on its disk: it stops with an error "
                  "when the disk is full, the frames written by then kept (a lower output.fps "
                  "or --duration writes less)",
                  folder.c_str(), human_bytes(need).c_str(), frames,
                  human_bytes(bytes_per_frame).c_str(), fps, human_bytes(free_bytes).c_str());
    return text;
}

}  // namespace buoy
