#pragma once
// How a Simulation runs as one part of a world split over several processes (src/parallel/
// implements it over MPI; the core knows nothing of MPI). Each part owns the particles of the
// grid cells in its region and, for one step, holds copies (ghosts) of the particles of other
// parts within reach of its own: two support radii, so that every ghost within one support
// radius of an owned particle has its own neighbours, and so the density and pressure the
// force pass reads, without a second exchange.
#include <cstdint>
#include <initializer_list>
#include <vector>

#include <glm/vec3.hpp>

#include "base/padded_vector.hpp"
#include "sph/fluid_state.hpp"
#include "sph/grid.hpp"

namespace buoy {

class FluidExchange {
  public:
    virtual ~FluidExchange() = default;

    // Called before each re-sort. `fluid` holds this part's owned particles (positions,
    // velocities, ids; the other arrays are not read), in the order of the cells they were
    // sorted into last (`last_cells`, one key each) or, at the first call, every particle of
    // the world in the order it was made, the same on every part (`last_cells` empty); a
    // nozzle's new particles, which only the part owning their cells keeps, come last. Leaves
    // in `fluid` the particles whose cells this part now owns and the ghosts, merged in the
    // order of the cells they were last sorted into, so that the stable re-sort gives every
    // cell the order a single process gives it; `ghost` is 1 for each ghost.
    // `carried`: per-particle arrays the world carries from step to step beside `fluid` (the
    // continuity density, the viscosity switch's alphas, DFSPH's warm starts and pressures),
    // at most kMaxCarried; each of the
    // fluid's length travels with its particles and is left of the new length, and each of
    // another length (one not yet made) is left as it is.
    static constexpr size_t kMaxCarried = 3;
    // The `last_cells` entry of a particle made since the last re-sort (a nozzle's): it is
    // merged after all the sorted ones, in the order of the ids.
    static constexpr uint32_t kNotSorted = 0xFFFFFFFFu;
    // `staging`: arrays idle during the call (the world's re-sort buffers) that the merge
    // writes into and swaps with the fluid's, which it then leaves there; and `marks`, one
    // byte per particle of `fluid` for the call's own use.
    struct Staging {
        ParticleFloats *x, *y, *z, *vx, *vy, *vz;
        std::vector<uint32_t>* id;
        std::vector<uint8_t>* marks;
    };
    virtual void exchange(const GridGeometry& grid, FluidState& fluid,
                          const std::vector<uint32_t>& last_cells, std::vector<uint8_t>& ghost,
                          const std::vector<ParticleFloats*>& carried, const Staging& staging) = 0;

    // Between exchanges, for solvers that iterate within a step (DFSPH): plan_ghost_updates,
    // after the re-sort that follows exchange(), learns from the particles' cells (`fluid` and
    // `ghost` in their sorted order) which owned particles other parts hold as ghosts and
    // which part owns each ghost here; update_ghosts then sets every ghost's values of the
    // given arrays (each of the fluid's length) to its owner's. Both are called by every part
    // at the same point of the step.
    virtual void plan_ghost_updates(const GridGeometry& grid, const FluidState& fluid,
                                    const std::vector<uint8_t>& ghost) = 0;
    virtual void update_ghosts(std::initializer_list<float*> arrays) = 0;

    // Reductions over all parts, each called by every part at the same point of the step.
    virtual double max_over_parts(double value) = 0;
    virtual bool all_parts(bool value) = 0;
    // The same on every part, and the same for the same values on the same parts.
    virtual double sum_over_parts(double value) = 0;
    // Element by element, in place (exact where at most one part has a value other than 0).
    virtual void sum_over_parts(ParticleFloats& values) = 0;
    // Every part's values, one after the other in the order of the parts, on every part.
    virtual void gather_all(const std::vector<double>& mine, std::vector<double>& all) = 0;
    // Whether this part owns the cell of a point (a point outside the grid: part 0 does).
    virtual bool owns(const GridGeometry& grid, float x, float y, float z) const = 0;

    // The regions: a number that changes whenever they do (0 before the first exchange), and
    // after an exchange the box outside which this part holds no particle, owned or ghost:
    // its region widened by the ghosts' reach, the cells' jitter and a step's motion. The
    // walls a part keeps follow it (Simulation::keep_walls_near_region).
    virtual long regions_version() const = 0;
    // Before the first exchange: each part holds its own particles (a checkpoint's piece),
    // sorted by cell with their `last_cells`, each particle on one part only, instead of the
    // whole world; they go to the parts whose regions then hold them.
    virtual void begin_from_parts() = 0;
    // The bytes of the buffers it keeps between exchanges (for `buoy bench`).
    virtual double bytes_held() const = 0;
    virtual void held_box(const GridGeometry& grid, glm::dvec3& lo, glm::dvec3& hi) const = 0;
};

}  // namespace buoy
