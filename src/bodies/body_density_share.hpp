#pragma once
// Impulse coupling: a body's share of the density of the fluid next to it.
//
// The contact impulses keep fluid out of a body, but without this the fluid's density sum
// knows only fluid and walls: a particle against a body misses the body's part of its support
// and reads as a free surface. Then no pressure holds it there: it slides down the body's
// surface, the water around a body never settles, and a floating body sinks deeper than
// Archimedes says (d/R 1.08 for a ball half as dense as water; docs/validation.md).
//
// The share is the body's boundary particles' term of Akinci et al. 2012, eq. 6,
// sum_b psi_b W(x_i - x_b), over the samples the pressure coupling would put on the body
// (body_sampling.hpp), and it enters the density only: the body exerts no pressure force. A
// particle against the body is then pressed towards it by its fluid neighbours' pressure, and
// the contact impulse that stops it carries that push into the body, so momentum is still
// exchanged through the impulses alone.
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "base/padded_vector.hpp"
#include "bodies/rigid_world.hpp"
#include "buoy/scene.hpp"
#include "sph/fluid_params.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

class BodyDensityShare {
  public:
    // The body's samples (as sample_body with these arguments), sorted once into a grid of
    // cells at least one support radius wide in the body's frame, where they do not move.
    BodyDensityShare(const BodyDef& body, float spacing, int layers, float lattice_mass,
                     float support);

    // Adds the body's share to fluid.density for every fluid particle within the support
    // radius of a sample, with the body at `state`. Each particle's sum runs over the samples
    // in a fixed order, so the result does not depend on the number of threads.
    void add_to(const BodyState& state, const FluidParams& params, FluidState& fluid) const;

    size_t samples() const { return psi_.size(); }

  private:
    // Samples sorted by cell; cell c holds [cell_start_[c], cell_start_[c + 1]).
    ParticleFloats x_, y_, z_, psi_;
    std::vector<uint32_t> cell_start_;
    glm::vec3 origin_{0.0f};  // the lower corner of cell (0, 0, 0), body frame
    int cells_[3] = {1, 1, 1};
    float inverse_cell_ = 1.0f;
    float reach_ = 0.0f;  // samples' distance from the centre of mass at most, plus the support
};

}  // namespace buoy
