#include "sim/fluid_exchange.hpp"
#include "sim/simulation.hpp"

namespace buoy {

// What `buoy bench` reports as bytes per particle, over the fluid particles this world holds:
// each fluid particle's own bytes, DFSPH's solver arrays (3 of them carried through the
// re-sort) and the step's pairs as held, the record of WCSPH's pair walk, the walls this world
// holds, the arrays over the grid's cells (the fluid's, the walls' and the bodies' cell
// ranges and the sort's cursors) and, split over processes, the exchange's buffers, the ghost
// flags and the walls' indices in the whole set (the last cells share the sort's keys).
double Simulation::bytes_held() const {
    const double fluid = double(fluid_.size()), walls = double(boundary_.size());
    const double cell_arrays = double(fluid_cells_.start.size() + plan_.cursor.size() +
                                      boundary_cells_.start.size() + bodies_->cells().start.size());
    double bytes = double(bytes_per_fluid_particle(def_.solver)) * fluid +
                   double(visit_log_.bytes_held()) + double(kBytesPerWallParticle) * walls +
                   double(sizeof(uint32_t)) * cell_arrays +
                   (exchange_ ? exchange_->bytes_held() + double(ghost_.capacity()) +
                                    double(ghost_scratch_.capacity()) +
                                    double(wall_whole_index_.capacity() * sizeof(uint32_t)) +
                                    double(whole_walls_kappa_density_.capacity() * sizeof(float))
                              : 0.0);
    if (def_.solver.is_dfsph()) {
        bytes += double(DfsphState::bytes_per_particle + 3 * sizeof(float)) * fluid +
                 double(dfsph_.pairs.bytes());
        if (dfsph_.pressure_walls)
            bytes += double(DfsphState::Walls::bytes_per_particle) * walls +
                     double(dfsph_.walls.pairs.bytes());
    }
    return bytes;
}

}  // namespace buoy
