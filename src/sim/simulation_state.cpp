// The state that carries from one step to the next (Simulation::save_state, restore_state;
// io/checkpoint.hpp stores it).
#include <stdexcept>
#include <string>

#include "base/state_stream.hpp"
#include "sim/fluid_exchange.hpp"
#include "sim/simulation.hpp"

namespace buoy {

std::string Simulation::save_state() const {
    return save_state(fluid_, carried_density_, switch_alpha_, dfsph_.kappa_density,
                      dfsph_.kappa_divergence, dfsph_.applied, stats_);
}

void Simulation::place_carried(const std::vector<ParticleFloats>& whole_carried,
                               const ParticleFloats& none, const ParticleFloats* places[5]) const {
    // Back in the places of carried_arrays()'s order; those the scene does not use are empty.
    const std::vector<const ParticleFloats*> own = carried_arrays();
    if (own.size() != whole_carried.size())
        throw std::logic_error("save_state: another number of carried arrays than the world's");
    const ParticleFloats* const mine[] = {&carried_density_, &switch_alpha_, &dfsph_.kappa_density,
                                          &dfsph_.kappa_divergence, &dfsph_.applied};
    for (size_t p = 0; p < 5; ++p) places[p] = &none;
    for (size_t k = 0; k < own.size(); ++k)
        for (size_t p = 0; p < 5; ++p)
            if (own[k] == mine[p]) places[p] = &whole_carried[k];
}

std::string Simulation::save_state(const FluidState& whole_fluid,
                                   const std::vector<ParticleFloats>& whole_carried,
                                   const RunStatistics& stats) const {
    const ParticleFloats none;
    const ParticleFloats* places[5];
    place_carried(whole_carried, none, places);
    return save_state(whole_fluid, *places[0], *places[1], *places[2], *places[3], *places[4],
                      stats);
}

namespace {

// The order of the state's fields (save_state), once for the writer and the splice.
struct StateFields {
    double time = 0.0;
    float last_dt = 0.0f;
    RunStatistics stats;
    uint64_t initial_particles = 0;
    uint32_t next_id = 0;
    ParticleFloats walls_kappa_density, walls_kappa_divergence;
};

void write_state(StateWriter& out, const StateFields& f, const FluidState& fluid,
                 const ParticleFloats& carried_density, const ParticleFloats& switch_alpha,
                 const ParticleFloats& kappa_density, const ParticleFloats& kappa_divergence,
                 const ParticleFloats& applied) {
    out.value(f.time), out.value(f.last_dt), out.value(f.stats), out.value(f.initial_particles);
    out.array(fluid.x), out.array(fluid.y), out.array(fluid.z);
    out.array(fluid.vx), out.array(fluid.vy), out.array(fluid.vz);
    out.array(fluid.id), out.value(f.next_id);
    out.array(kappa_density), out.array(kappa_divergence), out.array(applied);
    out.array(f.walls_kappa_density), out.array(f.walls_kappa_divergence);
    out.array(carried_density);  // empty with summation density
    out.array(switch_alpha);     // empty without the viscosity switch
}

}  // namespace

std::string Simulation::save_state(const FluidState& fluid, const ParticleFloats& carried_density,
                                   const ParticleFloats& switch_alpha,
                                   const ParticleFloats& kappa_density,
                                   const ParticleFloats& kappa_divergence,
                                   const ParticleFloats& applied,
                                   const RunStatistics& stats) const {
    StateFields fields{time_,
                       last_dt_,
                       stats,
                       uint64_t(initial_particles_),
                       fluid_.next_id,
                       dfsph_.walls.kappa_density,
                       dfsph_.walls.kappa_divergence};
    if (walls_trimmed_ && dfsph_pressure_walls()) {
        // A part's walls are some of the whole set: the state holds the whole set's.
        fields.walls_kappa_density = whole_walls_kappa_density_;
        fields.walls_kappa_divergence.assign(whole_walls_kappa_density_.size(), 0.0f);
    }
    StateWriter out;
    write_state(out, fields, fluid, carried_density, switch_alpha, kappa_density, kappa_divergence,
                applied);
    out.value(uint64_t(emitters_.size()));
    for (const Emitter& e : emitters_) e.save(out);
    bodies_->save(out);
    return out.bytes();
}

std::string Simulation::state_with_fluid(const std::string& state, const FluidState& whole_fluid,
                                         const std::vector<ParticleFloats>& whole_carried) const {
    StateReader in(state);
    StateFields f;
    in.value(f.time), in.value(f.last_dt), in.value(f.stats), in.value(f.initial_particles);
    ParticleFloats skipped;
    std::vector<uint32_t> skipped_ids;
    for (int a = 0; a < 6; ++a) in.array(skipped);  // x, y, z, vx, vy, vz
    in.array(skipped_ids), in.value(f.next_id);
    for (int a = 0; a < 3; ++a) in.array(skipped);  // kappa_density, kappa_divergence, applied
    in.array(f.walls_kappa_density), in.array(f.walls_kappa_divergence);
    in.array(skipped), in.array(skipped);  // carried density, switch alphas
    const ParticleFloats none;
    const ParticleFloats* places[5];
    place_carried(whole_carried, none, places);
    StateWriter out;
    write_state(out, f, whole_fluid, *places[0], *places[1], *places[2], *places[3], *places[4]);
    return out.bytes() + std::string(in.rest());  // the nozzles and the bodies, as saved
}

void Simulation::restore_state(const std::string& bytes, bool own_part) {
    StateReader in(bytes);
    in.value(time_), in.value(last_dt_), in.value(stats_);
    initial_particles_ = size_t(in.value<uint64_t>());
    in.array(fluid_.x), in.array(fluid_.y), in.array(fluid_.z);
    in.array(fluid_.vx), in.array(fluid_.vy), in.array(fluid_.vz);
    in.array(fluid_.id), in.value(fluid_.next_id);
    const size_t n = fluid_.x.size();
    for (size_t size : {fluid_.y.size(), fluid_.z.size(), fluid_.vx.size(), fluid_.vy.size(),
                        fluid_.vz.size(), fluid_.id.size()})
        if (size != n) throw std::runtime_error("the fluid's arrays differ in length");
    fluid_.resize(n);  // the derived arrays, recomputed by refresh()
    in.array(dfsph_.kappa_density), in.array(dfsph_.kappa_divergence), in.array(dfsph_.applied);
    in.array(dfsph_.walls.kappa_density), in.array(dfsph_.walls.kappa_divergence);
    if (def_.solver.is_dfsph()) {
        if (dfsph_.kappa_density.size() != n || dfsph_.kappa_divergence.size() != n ||
            dfsph_.applied.size() != n)
            throw std::runtime_error("the solver's arrays differ from the fluid's in length");
        dfsph_.resize(n);
        if (dfsph_.walls.kappa_density.size() != dfsph_.walls.kappa_divergence.size())
            throw std::runtime_error("the walls' arrays differ in length");
        dfsph_.walls.resize(dfsph_.walls.kappa_density.size());
        if (walls_trimmed_ && dfsph_.pressure_walls) {
            if (dfsph_.walls.kappa_density.size() != walls_in_scene_)
                throw std::runtime_error("the walls' arrays differ from the scene's walls");
            whole_walls_kappa_density_ = dfsph_.walls.kappa_density;
            walls_warm_start_from_whole();
        }
    }
    in.array(carried_density_);
    if (carried_density_.size() != (params_.continuity ? n : 0))
        throw std::runtime_error("the carried density differs from the fluid's in length");
    density_step_ = 0.0f;  // saved after a refresh: the density is the positions' own
    in.array(switch_alpha_);
    if (switch_alpha_.size() != (params_.viscosity_switch ? n : 0))
        throw std::runtime_error("the viscosity switch's alphas differ from the fluid's in length");
    switch_step_ = 0.0f;  // (likewise advanced before it was saved)
    if (in.value<uint64_t>() != emitters_.size())
        throw std::runtime_error("another number of nozzles");
    for (Emitter& e : emitters_) e.restore(in);
    bodies_->restore(in);
    if (!in.at_end()) throw std::runtime_error("bytes left over");
    // The state was saved after a refresh (a written frame): redo it for these arrays (a sort
    // of sorted particles keeps their order), and keep the statistics as saved, which count it.
    const RunStatistics saved = stats_;
    pending_part_start_ = false;  // the state holds the whole world, or this part's piece
    if (own_part) {
        if (!exchange_) throw std::logic_error("restore_state: a part's state without an exchange");
        // Saved after a refresh: each particle lies in the cell it was last sorted into.
        last_cells_.resize(n);
        for (size_t i = 0; i < n; ++i)
            if (!grid_.key_of(fluid_.x[i], fluid_.y[i], fluid_.z[i], last_cells_[i]))
                throw std::runtime_error("a particle outside the domain");
        exchange_->begin_from_parts();
    }
    mark_stale();
    refresh();
    stats_ = saved;
}

}  // namespace buoy
