#pragma once
#include <string>

namespace buoy {

// The bytes free on the disk that holds `folder` for an unprivileged writer; nothing known: a
// negative value.
double free_disk_bytes(const std::string& folder);

// A warning, or "" when it fits: the `frames` still to write, of up to `bytes_per_frame`
// each, need more than the `free_bytes` on the disk of `folder` (its figures in the text).
std::string disk_space_warning(const std::string& folder, double frames, double bytes_per_frame,
                               double fps, double free_bytes);

}  // namespace buoy
