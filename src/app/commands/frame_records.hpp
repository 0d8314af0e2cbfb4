#pragma once
// What `buoy run` writes beside each frame, alike for one process and for several: the loads'
// rows and the checkpoint.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"

namespace buoy {

// output.loads: the fluid's mean force on the container over each frame, from the impulse the
// world sums (RunStatistics::container_impulse); the first row ends the first frame.
class LoadRows {
  public:
    LoadRows(double time, glm::dvec3 impulse) : time_(time), impulse_(impulse) {}
    void add(CsvWriter& table, double time, glm::dvec3 impulse);

  private:
    double time_;
    glm::dvec3 impulse_;
};

// The checkpoint after a frame, less the world's state: the tables' lengths (bodies and loads
// null where the run has none) and the frames' times.
Checkpoint frame_checkpoint(uint64_t fingerprint, const std::vector<double>& frame_times,
                            const CsvWriter& probes, const CsvWriter* bodies,
                            const CsvWriter* loads, double wall_seconds);

}  // namespace buoy
