#pragma once
#include "base/state_stream.hpp"
// A nozzle that pours fluid: a disc of lattice points (radius r, spacing s) perpendicular
// to the direction, released as one layer each time the stream has advanced one spacing, so
// the full flow rate is speed * pi r^2 (about speed * pi r^2 / s^3 particles per second). A
// lower `rate` releases the layers further apart along the stream.
#include <vector>

#include <glm/vec3.hpp>

#include "buoy/scene.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

class Emitter {
  public:
    Emitter(const EmitterDef& def, float spacing, const std::vector<ObstacleDef>& obstacles);

    // Adds the layers due during [time, time + dt) to `fluid`; returns how many particles.
    long emit(double time, double dt, FluidState& fluid);

    // Pours `particles` more from `time` on: started now if it was to start later, and
    // without a stop time.
    void extend(long particles, double time);

    long emitted() const { return emitted_; }
    // What changes as it pours (the checkpoint's part: io/checkpoint.hpp).
    void save(StateWriter& out) const;
    void restore(StateReader& in);
    size_t layer_size() const { return disc_.size(); }
    // Particles per second when a layer leaves every spacing.
    double full_rate() const { return double(def_.speed) * double(disc_.size()) / spacing_; }

  private:
    EmitterDef def_;
    float spacing_;
    std::vector<glm::vec3> disc_;  // offsets in the nozzle plane
    double layer_gap_ = 0.0;       // distance the stream advances between layers (>= s)
    double travelled_ = 0.0;       // distance the stream advanced since the last layer
    long emitted_ = 0;
};

}  // namespace buoy
