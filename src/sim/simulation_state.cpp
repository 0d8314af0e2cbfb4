// The state that carries from one step to the next (Simulation::save_state, restore_state;
// io/checkpoint.hpp stores it).
#include <stdexcept>
#include <string>

#include "base/state_stream.hpp"
#include "sim/simulation.hpp"

namespace buoy {

std::string Simulation::save_state() const {
    return save_state(fluid_, carried_density_, switch_alpha_, dfsph_.kappa_density,
                      dfsph_.kappa_divergence, dfsph_.applied, stats_);
}

std::string Simulation::save_state(const FluidState& whole_fluid,
                                   const std::vector<std::vector<float>>& whole_carried,
                                   const RunStatistics& stats) const {
    // Back in the places of carried_arrays()'s order; those the scene does not use are empty.
    const std::vector<float> none;
    const std::vector<float>* arrays[] = {&none, &none, &none, &none, &none};
    const std::vector<const std::vector<float>*> own = carried_arrays();
    if (own.size() != whole_carried.size())
        throw std::logic_error("save_state: another number of carried arrays than the world's");
    const std::vector<float>* places[] = {&carried_density_, &switch_alpha_, &dfsph_.kappa_density,
                                          &dfsph_.kappa_divergence, &dfsph_.applied};
    for (size_t k = 0; k < own.size(); ++k)
        for (size_t p = 0; p < 5; ++p)
            if (own[k] == places[p]) arrays[p] = &whole_carried[k];
    return save_state(whole_fluid, *arrays[0], *arrays[1], *arrays[2], *arrays[3], *arrays[4],
                      stats);
}

std::string Simulation::save_state(const FluidState& fluid,
                                   const std::vector<float>& carried_density,
                                   const std::vector<float>& switch_alpha,
                                   const std::vector<float>& kappa_density,
                                   const std::vector<float>& kappa_divergence,
                                   const std::vector<float>& applied,
                                   const RunStatistics& stats) const {
    StateWriter out;
    out.value(time_), out.value(last_dt_), out.value(stats),
        out.value(uint64_t(initial_particles_));
    out.array(fluid.x), out.array(fluid.y), out.array(fluid.z);
    out.array(fluid.vx), out.array(fluid.vy), out.array(fluid.vz);
    out.array(fluid.id), out.value(fluid_.next_id);
    out.array(kappa_density), out.array(kappa_divergence), out.array(applied);
    out.array(dfsph_.walls.kappa_density), out.array(dfsph_.walls.kappa_divergence);
    out.array(carried_density);  // empty with summation density
    out.array(switch_alpha);     // empty without the viscosity switch
    out.value(uint64_t(emitters_.size()));
    for (const Emitter& e : emitters_) e.save(out);
    bodies_->save(out);
    return out.bytes();
}

void Simulation::restore_state(const std::string& bytes) {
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
    mark_stale();
    refresh();
    stats_ = saved;
}

}  // namespace buoy
