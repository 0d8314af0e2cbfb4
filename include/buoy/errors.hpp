#pragma once
// Buoy's public API: the errors it throws besides the standard library's.
#include <stdexcept>

namespace buoy {

// Bad user input: the message names the file, the key path and the offending value, on one
// line (the command prints it and exits with status 2).
class SceneError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The run diverged: NaN, or speeds far beyond the time-step bound. The message says at which
// step and time, and which of the scene's keys to change.
class SimulationError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace buoy
