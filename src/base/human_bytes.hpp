#pragma once
#include <string>

namespace buoy {

// A size as the messages give it: "97.7 KiB", "256 MiB", "1.5 GiB".
std::string human_bytes(double bytes);

}  // namespace buoy
