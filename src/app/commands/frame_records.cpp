#include "app/commands/frame_records.hpp"

namespace buoy {

void LoadRows::add(CsvWriter& table, double time, glm::dvec3 impulse) {
    if (time <= time_) return;
    const glm::dvec3 force = (impulse - impulse_) / (time - time_);
    table.row(time, {force.x, force.y, force.z});
    impulse_ = impulse, time_ = time;
}

Checkpoint frame_checkpoint(uint64_t fingerprint, const std::vector<double>& frame_times,
                            const CsvWriter& probes, const CsvWriter* bodies,
                            const CsvWriter* loads, double wall_seconds) {
    Checkpoint c;
    c.scene_fingerprint = fingerprint;
    c.frame_times = frame_times;
    c.probes_bytes = probes.bytes();
    c.bodies_bytes = bodies ? bodies->bytes() : 0;
    c.loads_bytes = loads ? loads->bytes() : 0;
    c.wall_seconds = wall_seconds;
    return c;
}

}  // namespace buoy
