#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/geometric.hpp>

#include "boundary/box_sampling.hpp"
#include "boundary/containment.hpp"
#include "boundary/tank_motion.hpp"
#include "buoy/scene.hpp"
#include "sim/fluid_exchange.hpp"
#include "sim/probe_readings.hpp"
#include "sim/scene_limits.hpp"
#include "sim/stage_timer.hpp"
#include "sim/thread_count_scope.hpp"
#include "sph/cell_keys.hpp"
#include "sph/kernel_pairs.hpp"
#include "sph/reduce.hpp"
#include "sph/time_step.hpp"
#include "sph/viscosity_switch.hpp"

namespace buoy {
namespace {

// A run is stopped as diverged when a particle moves faster than this many speeds of sound.
constexpr float kBlowUpSpeedFactor = 10.0f;
// A gravity above this (about 100 g, more than any planet's surface) is named in the
// blow-up message as the likely cause.
constexpr double kImplausibleGravity = 1000.0;

float default_speed_of_sound(const WorldDef& def) {
    // In double, as throw_if_diverged: a float square of 1e38 m/s^2 would be inf.
    const float g = float(glm::length(glm::dvec3(def.solver.gravity)));
    const float floor_y = def.container.box.min.y;
    float v = 1.0f;  // never below 1 m/s: a still scene still needs a stiff fluid
    for (const auto& b : def.fluid) {
        v = std::max(v, std::sqrt(2.0f * g * (b.box.max.y - floor_y)));
        v = std::max(v, std::sqrt(b.velocity.x * b.velocity.x + b.velocity.y * b.velocity.y +
                                  b.velocity.z * b.velocity.z));
    }
    for (const auto& e : def.emitters)
        v = std::max(v, std::sqrt(e.speed * e.speed + 2.0f * g * (e.position.y - floor_y)));
    // Water that a shaken tank's walls leave behind moves at the tank's speed in its frame.
    if (def.container.motion) v = std::max(v, float(def.container.motion->peak_speed()));
    return 10.0f * v;
}

void sort_boundary(const GridGeometry& grid, BoundaryParticles& b, CellRanges& cells,
                   const SimdChoice& simd) {
    SortPlan plan;
    plan_cell_sort(grid, b.x, b.y, b.z, plan, cells, simd);
    BoundaryParticles sorted;
    gather(plan.new_to_old, gather_pair(b.x, sorted.x), gather_pair(b.y, sorted.y),
           gather_pair(b.z, sorted.z), gather_pair(b.psi, sorted.psi));
    sorted.density.assign(sorted.x.size(), 0.0f);
    sorted.pressure.assign(sorted.x.size(), 0.0f);
    b = std::move(sorted);
}

}  // namespace

float lattice_particle_mass(float spacing, float rest_density, const KernelConstants& kernel,
                            KernelPair pair) {
    const int r = int(std::ceil(kernel.h / spacing));
    const double sum = with_kernel_pair(pair, [&](auto kernels) {
        double s = 0.0;
        for (int i = -r; i <= r; ++i)
            for (int j = -r; j <= r; ++j)
                for (int k = -r; k <= r; ++k)
                    s += kernels.density(kernel, float(i * i + j * j + k * k) * spacing * spacing);
        return s;
    });
    return float(double(rest_density) / sum);
}

Simulation::Simulation(const WorldDef& def, const ExecutionOptions& options)
    : def_(def), options_(options) {
    const ThreadCountScope threads(options_.threads);
    params_.simd = options_.simd;
    const SolverDef& sd = def.solver;
    const float s = sd.particle_spacing;
    const float h = sd.support_factor * s;
    params_.kernel = KernelConstants::for_support(h);
    params_.spacing = s;
    params_.rest_density = sd.rest_density;
    params_.kernel_pair = sd.kernel;
    params_.mass = lattice_particle_mass(s, sd.rest_density, params_.kernel, sd.kernel);
    params_.speed_of_sound = sd.speed_of_sound.value_or(default_speed_of_sound(def));
    params_.viscosity = sd.viscosity;
    params_.artificial_viscosity = sd.artificial_viscosity;
    if (sd.viscosity_switch) {
        params_.viscosity_switch = true;
        params_.switch_alpha_min = sd.viscosity_switch->alpha_min;
        params_.switch_alpha_max = sd.viscosity_switch->alpha_max;
        params_.switch_decay = sd.viscosity_switch->decay;
    }
    params_.surface_tension = sd.surface_tension;
    params_.tension_model = sd.surface_tension_model;
    set_adhesion(sd.adhesion);
    // Default threshold: a tenth of the colour-field gradient across a flat free surface
    // (about 1/h), so only particles within about one support of the surface feel tension.
    params_.surface_threshold = sd.surface_threshold > 0.0f ? sd.surface_threshold : 0.1f / h;
    params_.gravity = sd.gravity;
    params_.eos = sd.eos;
    params_.tait_gamma = sd.tait_gamma;
    const float c2 = params_.speed_of_sound * params_.speed_of_sound;
    params_.tait_b = sd.rest_density * c2 / sd.tait_gamma;
    params_.stiffness = sd.stiffness.value_or(c2);
    params_.no_slip = def.container.slip == Slip::NoSlip;
    params_.continuity = sd.carries_density() && !sd.is_dfsph();
    if (params_.continuity && sd.density_diffusion.on()) {
        params_.diffusion = sd.density_diffusion.delta * 0.5f * h * params_.speed_of_sound;
        const float dp_drho = sd.eos == EquationOfState::Tait ? c2 : params_.stiffness;
        if (sd.density_diffusion.model == DensityDiffusionModel::Fourtakas2019)
            params_.diffusion_hydrostatic = sd.rest_density / dp_drho;
    }
    dfsph_.alpha_cap = kAlphaCapFactor * lattice_alpha(params_);
    dfsph_.pressure_walls = def.solver.dfsph.pressure_walls;
    dfsph_.walls.alpha_cap = dfsph_.alpha_cap;

    // Domain: the container with room for the wall layers, and as much again above an open
    // top for splashes; particles leaving it are removed and counted. The room is a whole
    // number of cells, so that the cells' edges lie on the container's walls: fluid sampled
    // on the lattice from a wall then fills whole cells (2 x 2 x 1 particles at h = 2 s), as
    // do the wall layers, and the cell groups of the SIMD sums are full.
    const int layers = boundary_layers(s, h);
    const glm::vec3 pad(std::ceil(float(layers + 1) * s / h) * h);
    glm::vec3 lo = def.container.box.min - pad, hi = def.container.box.max + pad;
    if (def.container.open_top) hi.y += def.container.box.extent().y;
    grid_ = GridGeometry::covering(lo, hi, h, kGridZSplit);
    cells_grid_ = grid_;
    check_scene_size(def, grid_, layers,
                     options_.memory_budget_bytes.value_or(physical_memory_bytes()),
                     size_t(std::max(1, options_.parts)));
    check_float_range(def, params_);

    build_walls();
    bodies_ = std::make_unique<RigidBodies>(def, params_, layers);
    bodies_->place_particles(grid_, params_.simd);

    // Fluid blocks on the lattice, none inside (or within half a spacing of) an obstacle and
    // none twice where blocks overlap.
    // A part of a split world reserves nothing: it holds a share, known after its first
    // exchange.
    const int parts = std::max(1, options_.parts);
    const size_t capacity =
        parts > 1 ? 0 : size_t(fluid_particle_bound(def).total());  // within 2e9 (checked)
    fluid_.mass = params_.mass;
    particle_capacity_ = capacity;
    fluid_.reserve(particle_capacity_);
    for (size_t bi = 0; bi < def.fluid.size(); ++bi) {
        const FluidBlockDef& block = def.fluid[bi];
        long n[3];
        for (int a = 0; a < 3; ++a) n[a] = std::max(1L, std::lround(block.box.extent()[a] / s));
        // A box's first particle half a spacing inside its corner; an ellipsoid's lattice
        // centred on its centre, so that the drop is symmetric.
        glm::vec3 corner = block.box.min;
        if (block.is_ellipsoid())
            for (int a = 0; a < 3; ++a) corner[a] = block.centre()[a] - 0.5f * float(n[a]) * s;
        for (long i = 0; i < n[0]; ++i)
            for (long j = 0; j < n[1]; ++j)
                for (long k = 0; k < n[2]; ++k) {
                    const glm::vec3 p =
                        corner + glm::vec3(float(i) + 0.5f, float(j) + 0.5f, float(k) + 0.5f) * s;
                    if (!block.contains(p)) continue;  // outside the ellipsoid
                    if (inside_any(def.obstacles, p, 0.5f * s)) continue;
                    // Fluid where a body starts is not created (it would be squeezed out).
                    bool in_body = false;
                    for (const BodyDef& body : def.bodies)
                        in_body = in_body || body.contains(p, 0.5f * s);
                    if (in_body) continue;
                    bool earlier = false;
                    for (size_t e = 0; e < bi; ++e) earlier = earlier || def.fluid[e].contains(p);
                    if (earlier) continue;
                    uint32_t key = 0;
                    if (parts > 1 && grid_.key_of(p.x, p.y, p.z, key) &&
                        long(key) % parts != options_.part) {
                        ++fluid_.next_id;  // another part's particle, with this id
                        continue;
                    }
                    fluid_.add(p.x, p.y, p.z, block.velocity.x, block.velocity.y, block.velocity.z);
                }
    }
    initial_particles_ = fluid_.next_id;  // (every part's: the ids are the whole world's)
    pending_part_start_ = parts > 1;
    for (auto* a :
         {&scratch_.x, &scratch_.y, &scratch_.z, &scratch_.vx, &scratch_.vy, &scratch_.vz})
        a->reserve(capacity);
    scratch_.id.reserve(capacity);
    if (params_.muller_tension()) scratch_.spare.reserve(capacity);
    if (params_.csf_tension() || params_.akinci_tension())
        normals_.reserve(capacity, params_.csf_tension());
    if (params_.continuity || params_.viscosity_switch) {
        scratch_.density.reserve(capacity);
        scratch_.density_rate.reserve(capacity);
    }
    if (params_.continuity) carried_density_.reserve(capacity);
    if (params_.viscosity_switch) switch_alpha_.reserve(capacity);
    for (size_t i = 0; i < def.emitters.size(); ++i) {
        emitters_.emplace_back(def.emitters[i], s, def.obstacles);
        const Emitter& e = emitters_.back();
        const std::string where = def.source + ": emitters[" + std::to_string(i) + "]";
        if (e.layer_size() == 0)
            throw SceneError(where + ".position: the nozzle lies inside an obstacle");
        if (def.emitters[i].rate > e.full_rate() * (1.0 + 1e-9)) {
            char msg[200];
            std::snprintf(msg, sizeof msg,
                          ".rate: %g particles/s is more than this nozzle pours at its speed "
                          "(%.4g particles/s); raise speed or radius",
                          def.emitters[i].rate, e.full_rate());
            throw SceneError(where + msg);
        }
    }
}

void Simulation::set_arrays_in_place(bool on) {
    if (on && !arrays_in_place_) fluid_.reserve(std::max(particle_capacity_, fluid_.size()));
    arrays_in_place_ = on;
}

void Simulation::pour(const EmitterDef& nozzle, long particles) {
    particle_capacity_ += size_t(std::max(0L, particles));
    if (arrays_in_place_) fluid_.reserve(particle_capacity_);
    if (emitters_.empty()) {
        EmitterDef e = nozzle;
        e.max_particles = 0;
        emitters_.emplace_back(e, params_.spacing, def_.obstacles);
    }
    emitters_.front().extend(particles, time_);
}

void Simulation::drop_body(size_t body, glm::vec3 position) {
    bodies_->teleport(body, position, time_);
    mark_stale();
}

void Simulation::shake_tank(const TankMotionDef& motion) {
    def_.container.motion = motion;
}

void Simulation::push_fluid(glm::vec3 centre, float radius, glm::vec3 velocity_change) {
    const ThreadCountScope threads(options_.threads);
    const size_t n = fluid_.size();
    const float inv_radius = 1.0f / radius;
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3 d = glm::vec3(fluid_.x[i], fluid_.y[i], fluid_.z[i]) - centre;
        const float q = 1.0f - glm::length(d) * inv_radius;
        if (q <= 0.0f) continue;
        const float w = q * q;
        fluid_.vx[i] += w * velocity_change.x;
        fluid_.vy[i] += w * velocity_change.y;
        fluid_.vz[i] += w * velocity_change.z;
    }
}

long Simulation::emitted_particles() const {
    long n = 0;
    for (const auto& e : emitters_) n += e.emitted();
    return n;
}

NeighbourSets Simulation::neighbour_sets() const {
    NeighbourSets sets{cells_grid_,
                       fluid_cells_,
                       boundary_,
                       boundary_cells_,
                       &bodies_->particles(),
                       &bodies_->cells(),
                       def_.coupling.slip == Slip::NoSlip};
    // The force sums take 3 arrays, 7 with surface tension.
    if (params_.muller_tension()) scratch_.spare.resize(fluid_.size());
    sets.scratch = {scratch_.x.data(),    scratch_.y.data(),  scratch_.z.data(),
                    scratch_.vx.data(),   scratch_.vy.data(), scratch_.vz.data(),
                    scratch_.spare.data()};
    sets.scratch_size = std::min({scratch_.x.size(), scratch_.y.size(), scratch_.z.size(),
                                  scratch_.vx.size(), scratch_.vy.size(), scratch_.vz.size()});
    sets.visit_log = &visit_log_;
    // The continuity density's rate, once there is a carried density to diffuse.
    if (params_.continuity && carried_density_.size() == fluid_.size() && fluid_.size() > 0) {
        scratch_.density_rate.resize(fluid_.size());
        sets.continuity = {carried_density_.data(), scratch_.density_rate.data()};
    }
    // Morris & Monaghan's switch: the velocity terms of the same rate (no carried density),
    // and, once the refresh has advanced them, the particles' alphas.
    if (params_.viscosity_switch && fluid_.size() > 0) {
        scratch_.density_rate.resize(fluid_.size());
        sets.continuity = {nullptr, scratch_.density_rate.data()};
        if (switch_alpha_.size() == fluid_.size()) sets.artificial_alpha = switch_alpha_.data();
    }
    return sets;
}

void Simulation::set_exchange(FluidExchange* exchange) {
    exchange_ = exchange;
    mark_stale();
    // The walls and the grid of other regions, or of a world no longer split: the whole again.
    if (walls_trimmed_) build_walls();
    walls_version_ = 0;
    if (cells_grid_.cell_count() != grid_.cell_count()) {
        cells_grid_ = grid_;
        fluid_cells_ = CellRanges{};
    }
    dfsph_.split = nullptr;
    if (!exchange_) {
        bodies_->set_contact_sums(nullptr);
        return bodies_->set_particle_force_reduction(nullptr);
    }
    carried_arrays_ = carried_arrays();
    bodies_->set_contact_sums(
        [this](const ImpulseScratch& scratch, glm::dvec3& j_sum, glm::dvec3& l_sum) {
            split_contact_sums(scratch, j_sum, l_sum);
        });
    if (def_.solver.is_dfsph()) {
        dfsph_split_.ghost = &ghost_;
        dfsph_split_.update_ghost_velocities = [this](FluidState& f) {
            exchange_->update_ghosts({f.vx.data(), f.vy.data(), f.vz.data()});
        };
        dfsph_split_.sum_over_parts = [this](double v) { return exchange_->sum_over_parts(v); };
        dfsph_split_.walls_from_owners = [this](ParticleFloats& values) {
            const BoundaryParticles& walls = boundary_;
            // After every exchange each part holds some of the walls (fit_to_region): the
            // owners' values meet in the whole set's.
            if (!walls_trimmed_)
                throw std::logic_error("walls_from_owners: the walls are not fitted to a region");
            ParticleFloats& whole = whole_walls_kappa_density_;
            std::fill(whole.begin(), whole.end(), 0.0f);
            for (size_t b = 0; b < values.size() && b < walls.size(); ++b)
                if (exchange_->owns(grid_, walls.x[b], walls.y[b], walls.z[b]))
                    whole[wall_whole_index_[b]] = values[b];
            exchange_->sum_over_parts(whole);
            for (size_t b = 0; b < values.size() && b < walls.size(); ++b)
                values[b] = whole[wall_whole_index_[b]];
        };
        dfsph_.split = &dfsph_split_;
    }
    // The bodies' share of the fluid's force from the process that owns each body particle's
    // cell, where all of its fluid neighbours are (sim/fluid_exchange.hpp).
    bodies_->set_particle_force_reduction([this](const BoundaryParticles& q, ParticleFloats& fx,
                                                 ParticleFloats& fy, ParticleFloats& fz) {
        for (size_t i = 0; i < q.size(); ++i)
            if (!exchange_->owns(grid_, q.x[i], q.y[i], q.z[i])) fx[i] = fy[i] = fz[i] = 0.0f;
        for (auto* f : {&fx, &fy, &fz}) exchange_->sum_over_parts(*f);
    });
}

// A nozzle's new particles, made alike by every part (the nozzles' state and the ids are the
// same everywhere): each part keeps those in the cells it owns, so each is held once, with
// the id a single process gives it, and marks them unsorted for the next exchange.
void Simulation::keep_own_new_particles(size_t first_new) {
    FluidState& f = fluid_;
    size_t kept = first_new;
    for (size_t i = first_new; i < f.size(); ++i)
        if (exchange_->owns(grid_, f.x[i], f.y[i], f.z[i])) move_particles(i, i + 1, kept++);
    f.resize(kept);
    last_cells_.resize(kept, FluidExchange::kNotSorted);
    ghost_.resize(kept, 0);
}

// Fluid particles [from, from_end) into the slots from `to` on (to <= from) of every
// per-particle array, the carried ones included where they hold them (the nozzles' new
// particles are not in them yet).
void Simulation::move_particles(size_t from, size_t from_end, size_t to) {
    if (to == from) return;
    FluidState& f = fluid_;
    auto move = [&](auto& a) {
        const size_t end = std::min(from_end, a.size());
        if (from < end)
            std::copy(a.begin() + ptrdiff_t(from), a.begin() + ptrdiff_t(end),
                      a.begin() + ptrdiff_t(to));
    };
    for (auto* a :
         {&f.x, &f.y, &f.z, &f.vx, &f.vy, &f.vz, &f.ax, &f.ay, &f.az, &f.density, &f.pressure})
        move(*a);
    move(f.id);
    move(f.neighbours);
    for (ParticleFloats* a : {&carried_density_, &switch_alpha_, &dfsph_.kappa_density,
                              &dfsph_.kappa_divergence, &dfsph_.applied})
        move(*a);
}

std::vector<ParticleFloats*> Simulation::carried_arrays() {
    std::vector<ParticleFloats*> carried;
    if (params_.continuity) carried.push_back(&carried_density_);
    if (params_.viscosity_switch) carried.push_back(&switch_alpha_);
    if (def_.solver.is_dfsph())
        for (auto* a : {&dfsph_.kappa_density, &dfsph_.kappa_divergence, &dfsph_.applied})
            carried.push_back(a);
    return carried;
}

std::vector<const ParticleFloats*> Simulation::carried_arrays() const {
    std::vector<const ParticleFloats*> carried;
    for (ParticleFloats* a : const_cast<Simulation*>(this)->carried_arrays()) carried.push_back(a);
    return carried;
}

size_t Simulation::owned_particles() const {
    size_t ghosts = 0;
    for (size_t i = 0; i < ghost_.size(); ++i) ghosts += ghost_[i];
    return fluid_.size() - ghosts;
}

void Simulation::drop_ghosts() {
    FluidState& f = fluid_;
    const size_t n = f.size();
    last_cells_.resize(n);
    // A ghost cell comes whole: the owned particles lie in stretches, each moved at once.
    size_t kept = 0;
    for (size_t i = 0; i < n;) {
        if (is_ghost(i)) {
            ++i;
            continue;
        }
        size_t end = i + 1;
        while (end < n && !is_ghost(end)) ++end;
        move_particles(i, end, kept);
        kept += end - i;
        i = end;
    }
    // Sorted this step and not moved since: inside the domain.
#pragma omp parallel for schedule(static)
    for (long i = 0; i < long(kept); ++i)
        grid_.key_of(f.x[size_t(i)], f.y[size_t(i)], f.z[size_t(i)], last_cells_[size_t(i)]);
    f.resize(kept);
    for (ParticleFloats* a : {&carried_density_, &switch_alpha_})
        if (a->size() == n) a->resize(kept);  // (those made)
    if (def_.solver.is_dfsph()) dfsph_.resize(kept);
    last_cells_.resize(kept);
    ghost_.assign(kept, 0);
    ghosts_held_ = false;
}

MotionStats Simulation::over_all_parts(MotionStats motion) const {
    if (!exchange_) return motion;
    motion.max_speed = float(exchange_->max_over_parts(motion.max_speed));
    motion.max_acceleration = float(exchange_->max_over_parts(motion.max_acceleration));
    motion.finite = exchange_->all_parts(motion.finite);
    return motion;
}

void Simulation::sort_fluid() {
    if (pending_part_start_ && !exchange_)
        throw SceneError("a world made as part " + std::to_string(options_.part) + " of " +
                         std::to_string(options_.parts) +
                         " holds that share of the fluid only: it steps split over as many "
                         "processes (SplitWorld), not alone");
    if (exchange_) {
        // A second re-sort without a step between (a refresh after a live change): the
        // ghosts of the first go before the next exchange.
        if (ghosts_held_) drop_ghosts();
        if (pending_part_start_) start_from_own_part();
        // The re-sort's buffers are idle until the gather below: the merge's staging.
        exchange_->exchange(grid_, fluid_, last_cells_, ghost_, carried_arrays_,
                            {&scratch_.x, &scratch_.y, &scratch_.z, &scratch_.vx, &scratch_.vy,
                             &scratch_.vz, &scratch_.id, &ghost_scratch_});
        fit_to_region();
        // One buffer: the last cells' until the exchange, the sort's keys until the ghosts
        // leave (drop_ghosts), when it holds the last cells again.
        plan_.keys = std::move(last_cells_);
        last_cells_ = {};
        ghosts_held_ = true;
    }
    plan_cell_sort(cells_grid_, fluid_.x, fluid_.y, fluid_.z, plan_, fluid_cells_, params_.simd);
    if (plan_.removed > 0 && windowed()) check_none_left_window();
    const auto& order = plan_.new_to_old;
    reorder_fluid(order);
    if (exchange_) {
        gather(order, gather_pair(ghost_, ghost_scratch_));
        std::swap(ghost_, ghost_scratch_);
        // DFSPH's iterations set the ghosts' velocities again and again within the step, and
        // CSF's and Akinci's surface tension the ghosts' densities and normals.
        if (def_.solver.is_dfsph() || params_.csf_tension() || params_.akinci_tension())
            exchange_->plan_ghost_updates(grid_, fluid_, ghost_);
        fluid_cells_.first_index = first_index_over_parts();
    }
    for (ParticleFloats* carried : {&carried_density_, &switch_alpha_}) {
        if (carried->empty()) continue;  // (not used, or not made yet)
        gather(order, gather_pair(*carried, scratch_.density));
        std::swap(*carried, scratch_.density);
    }
    if (def_.solver.is_dfsph()) {
        // The solvers' kappa travel with their particles (warm start); alpha is recomputed.
        dfsph_.resize(plan_.keys.size());
        gather(order, gather_pair(dfsph_.kappa_density, scratch_.kappa_density),
               gather_pair(dfsph_.kappa_divergence, scratch_.kappa_divergence),
               gather_pair(dfsph_.applied, scratch_.applied));
        std::swap(dfsph_.kappa_density, scratch_.kappa_density);
        std::swap(dfsph_.kappa_divergence, scratch_.kappa_divergence);
        std::swap(dfsph_.applied, scratch_.applied);
        dfsph_.resize(order.size());
    }
    stats_.particles_lost += long(plan_.removed);
    if (exchange_) {
        last_cells_ = std::move(plan_.keys);
        plan_.keys = {};
    }
}

// The scene's boundary particles (its container's walls and its obstacles), sorted by cell
// once, and their own share of their density.
void Simulation::build_walls() {
    if (walls_trimmed_ && dfsph_pressure_walls()) {
        // The whole set again: its warm starts with it.
        DfsphState::Walls& w = dfsph_.walls;
        w.kappa_density = whole_walls_kappa_density_;
        w.kappa_divergence.assign(w.kappa_density.size(), 0.0f);
        w.resize(w.kappa_density.size());
    }
    wall_whole_index_.clear();
    const float s = params_.spacing;
    const int layers = boundary_layers(s, params_.kernel.h);
    boundary_ = BoundaryParticles{};
    sample_container_walls(def_.container, s, layers, params_.mass, boundary_);
    for (const auto& o : def_.obstacles)
        sample_box_obstacle(o.box, s, layers, params_.mass, boundary_);
    sort_boundary(grid_, boundary_, boundary_cells_, params_.simd);
    const CellRanges none;
    const NeighbourSets walls_only{grid_, none, boundary_, boundary_cells_};
    compute_wall_share(walls_only, params_, wall_share_);
    walls_in_scene_ = boundary_.size();
    walls_trimmed_ = false;
}

bool Simulation::dfsph_pressure_walls() const {
    return def_.solver.is_dfsph() && dfsph_.pressure_walls;
}

// After an exchange that drew new regions: only the walls that a particle this part holds
// can reach, and the cell ranges of a window of the grid around them, so that a part's memory
// for the walls and the grid follows its region. Every part holds the particles of cells
// within the box held_box() gives; a neighbour run from such a particle covers cells up to
// two support radii away, and each wall kept has the neighbours it has on one process, in
// the same order. Trimmed walls are sampled again for the next regions. The rigid bodies'
// particles stay sorted on the whole grid, in one order on every part for the sums over the
// parts; only their cell ranges are drawn over the window (RigidBodies::place_particles).
void Simulation::fit_to_region() {
    const long version = exchange_->regions_version();
    if (version == walls_version_) return;
    walls_version_ = version;
    // DFSPH's walls that solve for their own pressure carry a warm start from step to step:
    // it is kept for the whole set (whole_walls_kappa_density_), each part's walls reading
    // their own from it.
    if (dfsph_pressure_walls() && !walls_trimmed_) {
        whole_walls_kappa_density_ = dfsph_.walls.kappa_density;
        whole_walls_kappa_density_.resize(boundary_.size(), 0.0f);
    }
    if (walls_trimmed_) build_walls();
    glm::dvec3 lo, hi;
    exchange_->held_box(grid_, lo, hi);
    const glm::dvec3 runs(2.0 * double(grid_.cell));
    lo -= runs, hi += runs;
    const glm::dvec3 cell(grid_.cell, grid_.cell, grid_.cell_z());
    auto near_region = [&](size_t b) {
        const double x = boundary_.x[b], y = boundary_.y[b], z = boundary_.z[b];
        return x >= lo.x && x <= hi.x && y >= lo.y && y <= hi.y && z >= lo.z && z <= hi.z;
    };
    size_t near_count = 0, first_near = boundary_.size();
    for (size_t b = 0; b < boundary_.size(); ++b)
        if (near_region(b)) first_near = std::min(first_near, b), ++near_count;
    const GridGeometry window = grid_.window(lo - cell, hi + cell, kColumnPhaseCycle);
    // The SIMD sums' vectors as one process lays them out (CellRanges::first_index): a run's
    // last vector ends at the run's end, but starts at the set's first particle where one
    // process's would start before it, and a set smaller than a vector takes one lane. So a
    // part whose walls would begin within the first vector of the whole set, or would be fewer
    // than a vector where the whole set is not, keeps the whole set's first vector of walls too
    // (walls no held particle reaches change no sum): then its sets start alike. Where those
    // lie outside the window, the grid stays whole. Otherwise every run's last vector ends at
    // its end (first_index a whole vector).
    constexpr size_t kWidest = kFrontPadBytes / sizeof(float);
    const bool with_first =
        near_count > 0 &&
        (first_near < kWidest || (near_count < kWidest && boundary_.size() >= kWidest));
    uint32_t key = 0;
    bool first_in_window = true;
    for (size_t b = 0; with_first && b < std::min(kWidest, boundary_.size()); ++b)
        first_in_window =
            first_in_window && window.key_of(boundary_.x[b], boundary_.y[b], boundary_.z[b], key);
    const bool whole = with_first && !first_in_window;
    std::vector<uint32_t> kept;
    kept.reserve(near_count + (with_first ? kWidest : 0));
    for (size_t b = 0; b < boundary_.size(); ++b)
        if ((with_first && b < kWidest) || near_region(b)) kept.push_back(uint32_t(b));
    BoundaryParticles near;
    ParticleFloats share;
    gather(kept, gather_pair(boundary_.x, near.x), gather_pair(boundary_.y, near.y),
           gather_pair(boundary_.z, near.z), gather_pair(boundary_.psi, near.psi),
           gather_pair(boundary_.density, near.density),
           gather_pair(boundary_.pressure, near.pressure), gather_pair(wall_share_, share));
    boundary_ = std::move(near);
    wall_share_ = std::move(share);
    walls_trimmed_ = true;
    const bool none_kept = kept.empty();
    if (dfsph_pressure_walls()) {
        wall_whole_index_ = std::move(kept);
        walls_warm_start_from_whole();
    }
    // The window: the box again and one more cell on every side, so it holds every wall kept.
    cells_grid_ = whole ? grid_ : window;
    fluid_cells_ = CellRanges{};
    plan_.cursor = {};  // sized for the whole grid until now
    // Already in cell order: the sort keeps it and draws the subset's cell ranges.
    SortPlan plan;
    CellRanges cells;
    plan_cell_sort(cells_grid_, boundary_.x, boundary_.y, boundary_.z, plan, cells, params_.simd);
    if (plan.removed != 0 || plan.new_to_old.size() != boundary_.size())
        throw std::logic_error("fit_to_region: a kept wall lies outside the window");
    cells.first_index = with_first || none_kept ? 0 : uint32_t(kWidest);
    boundary_cells_ = std::move(cells);
}

// The warm starts of this part's walls, from the whole set's (the walls take no part in the
// divergence solve: their kappa there stays 0).
void Simulation::walls_warm_start_from_whole() {
    DfsphState::Walls& w = dfsph_.walls;
    const size_t n = wall_whole_index_.size();
    w.kappa_density.resize(n);
    for (size_t b = 0; b < n; ++b)
        w.kappa_density[b] = whole_walls_kappa_density_[wall_whole_index_[b]];
    w.kappa_divergence.assign(n, 0.0f);
    w.resize(n);
}

// A particle that the sort on this part's window dropped though the whole grid holds it: it
// lay beyond the box the exchange said, which is a fault, not a particle lost.
void Simulation::check_none_left_window() const {
    for (size_t i = 0; i < plan_.keys.size(); ++i) {
        uint32_t key = 0;
        if (plan_.keys[i] == kOutsideKey &&
            grid_.key_of(fluid_.x[i], fluid_.y[i], fluid_.z[i], key))
            throw std::logic_error("a particle left its part's window of the grid");
    }
}

// The fluid's carried arrays (positions, velocities, ids) in the order `order` gives, through
// the re-sort buffers; the derived arrays (a, rho, p) are resized, to be recomputed.
void Simulation::reorder_fluid(const std::vector<uint32_t>& order) {
    gather(order, gather_pair(fluid_.x, scratch_.x), gather_pair(fluid_.y, scratch_.y),
           gather_pair(fluid_.z, scratch_.z), gather_pair(fluid_.vx, scratch_.vx),
           gather_pair(fluid_.vy, scratch_.vy), gather_pair(fluid_.vz, scratch_.vz),
           gather_pair(fluid_.id, scratch_.id));
    if (arrays_in_place_) {
        // Views held across the step keep seeing the world's arrays: the sorted copy goes back.
        copy_arrays(order.size(), gather_pair(scratch_.x, fluid_.x),
                    gather_pair(scratch_.y, fluid_.y), gather_pair(scratch_.z, fluid_.z),
                    gather_pair(scratch_.vx, fluid_.vx), gather_pair(scratch_.vy, fluid_.vy),
                    gather_pair(scratch_.vz, fluid_.vz), gather_pair(scratch_.id, fluid_.id));
    } else {
        std::swap(fluid_.x, scratch_.x);
        std::swap(fluid_.y, scratch_.y);
        std::swap(fluid_.z, scratch_.z);
        std::swap(fluid_.vx, scratch_.vx);
        std::swap(fluid_.vy, scratch_.vy);
        std::swap(fluid_.vz, scratch_.vz);
        std::swap(fluid_.id, scratch_.id);
    }
    fluid_.resize(order.size());
}

// A part's own particles as made (ExecutionOptions::parts), sorted by cell as one process
// sorts the whole world (a cell's particles in the order of their ids), for the first
// exchange to start from.
void Simulation::start_from_own_part() {
    pending_part_start_ = false;
    plan_cell_sort(grid_, fluid_.x, fluid_.y, fluid_.z, plan_, fluid_cells_, params_.simd);
    const auto& order = plan_.new_to_old;
    reorder_fluid(order);
    last_cells_.resize(order.size());
    for (size_t i = 0; i < order.size(); ++i) last_cells_[i] = plan_.keys[order[i]];
    exchange_->begin_from_parts();
}

uint32_t Simulation::first_index_over_parts() {
    // The keys of every part's first owned particles, as many as the widest vector holds:
    // those before this part's first cell are all one process holds before it, unless they
    // fill a vector, which is all the SIMD sums ask (CellRanges::first_index).
    constexpr size_t kWidest = kFrontPadBytes / sizeof(float);
    std::vector<double>& keys = first_keys_;
    keys.clear();
    uint32_t key = 0;
    for (size_t i = 0; i < fluid_.size() && keys.size() < kWidest; ++i)
        if (!ghost_[i] && grid_.key_of(fluid_.x[i], fluid_.y[i], fluid_.z[i], key))
            keys.push_back(double(key));
    exchange_->gather_all(keys, all_first_keys_);
    uint32_t first = 0;
    if (fluid_.size() == 0 || !grid_.key_of(fluid_.x[0], fluid_.y[0], fluid_.z[0], first)) return 0;
    const size_t before = size_t(std::count_if(all_first_keys_.begin(), all_first_keys_.end(),
                                               [&](double k) { return k < double(first); }));
    return uint32_t(std::min(before, kWidest));
}

// The particles moved (or came, went, were replaced): density and pressure are to be redone,
// and the density pass's record of the pair walk (PairVisitLog) no longer holds.
void Simulation::mark_stale() {
    fresh_ = false;
    visit_log_.valid = false;
}

void Simulation::update_density_and_pressure() {
    StageSeconds& t = stats_.stage_seconds;
    timed(t.grid, [&] { sort_fluid(); });
    timed(t.coupling, [&] {
        bodies_->place_particles(grid_, params_.simd, windowed() ? &cells_grid_ : nullptr);
    });
    const NeighbourSets sets = neighbour_sets();
    BoundaryParticles& body_particles = bodies_->particles_to_update();
    DensityStats d;
    if (def_.solver.is_dfsph()) {
        d = timed(t.density, [&] {
            return add_body_density_share(
                compute_density_and_factor(sets, params_, fluid_, dfsph_, &wall_share_));
        });
        timed(t.pressure, [&] { set_dfsph_pressures(); });  // the last step's, for output
    } else {
        // Impulse coupling adds the bodies' share to the fluid's densities afterwards, and so
        // needs the fluid's pressures again.
        const bool shared = bodies_->shares_density();
        d = timed(t.density, [&] {
            const DensityStats fluid_and_walls = compute_density_and_pressure(
                sets, params_, fluid_, boundary_, &wall_share_, &body_particles);
            return shared ? add_body_density_share(fluid_and_walls) : fluid_and_walls;
        });
        if (shared)
            timed(t.pressure, [&] { compute_pressure(params_, fluid_.density, fluid_.pressure); });
        if (params_.continuity)
            d = timed(t.pressure, [&] { return use_carried_density(sets.continuity); });
        if (params_.viscosity_switch)
            timed(t.pressure, [&] { advance_switch_alpha(sets.continuity); });
    }
    stats_.last_density = d;
    ++stats_.density_evaluations;
    stats_.sum_mean_neighbours += d.mean_neighbours;
    stats_.sum_mean_density_error += d.mean_density_error;
    stats_.max_density_error = std::max(stats_.max_density_error, d.max_density_error);
    fresh_ = true;
}

// The continuity density in place of the one just summed, advanced over the last step by the
// rate the pass gave (ContinuityRate: the positions and velocities after that step), and its
// pressures. The first time (and for a fluid that lost or gained particles without a step,
// which the nozzles and the re-sort keep from happening) it starts from the summed density,
// raised to rho0: a particle at the free surface lacks the neighbours it does not have, and
// carried, that deficit would have to be compressed away before it felt any pressure. For the
// same reason the carried density never falls below rho0 (where the clamped equation of state
// gives zero pressure anyway): a splash's spreading particles would otherwise carry on
// thinning, come back as voids that must be squeezed shut before they push, and their volumes
// m / rho would grow without bound in the diffusive term (a dam break blew up at its impact).
DensityStats Simulation::use_carried_density(const ContinuityRate& continuity) {
    const size_t n = fluid_.size();
    if (carried_density_.size() != n) {
        carried_density_.resize(n);
        for (size_t i = 0; i < n; ++i)
            carried_density_[i] = std::max(params_.rest_density, fluid_.density[i]);
    } else if (continuity.on() && density_step_ > 0.0f) {
        advance_density(density_step_, continuity.rate, params_.rest_density, carried_density_);
    }
    density_step_ = 0.0f;
    std::copy(carried_density_.begin(), carried_density_.end(), fluid_.density.begin());
    compute_pressure(params_, fluid_.density, fluid_.pressure);
    return density_stats(params_, fluid_);
}

// Morris & Monaghan's alphas advanced over the last step by the compression the density pass
// just measured (sph/viscosity_switch.hpp); the first time (and for a fluid that lost or
// gained particles without a step) they start at alpha_min.
void Simulation::advance_switch_alpha(const ContinuityRate& rate) {
    const size_t n = fluid_.size();
    if (switch_alpha_.size() != n)
        switch_alpha_.assign(n, params_.switch_alpha_min);
    else if (rate.on() && switch_step_ > 0.0f)
        advance_viscosity_switch(params_, switch_step_, rate.rate, fluid_.density.data(),
                                 switch_alpha_.data(), n);
    switch_step_ = 0.0f;
}

// Impulse coupling: the bodies' share of the density next to them (body_density_share.hpp).
DensityStats Simulation::add_body_density_share(const DensityStats& fluid_and_walls) {
    if (!bodies_->shares_density()) return fluid_and_walls;
    bodies_->add_density_share(params_, fluid_);
    return density_stats(params_, fluid_);
}

void Simulation::refresh() {
    const ThreadCountScope threads(options_.threads);
    if (!fresh_) update_density_and_pressure();
}

void Simulation::throw_if_diverged(const MotionStats& motion) const {
    if (motion.finite && motion.max_speed <= kBlowUpSpeedFactor * params_.speed_of_sound) return;
    const SolverDef& sd = def_.solver;
    char what[128];
    if (motion.finite)
        std::snprintf(what, sizeof what, "max speed %.4g m/s (speed of sound %.3g m/s)",
                      double(motion.max_speed), double(params_.speed_of_sound));
    else
        std::snprintf(what, sizeof what, "non-finite positions or velocities");
    // Advice in terms of the scene's own keys and values.
    char advice[256];
    if (sd.time_step_mode == TimeStepMode::Fixed)
        std::snprintf(advice, sizeof advice,
                      "try a smaller solver.time_step.fixed (now %g s) or \"mode\": \"cfl\"",
                      double(sd.time_step_fixed));
    else if (sd.is_dfsph())
        std::snprintf(advice, sizeof advice,
                      "try a smaller solver.time_step.max (now %g s) or time_step.cfl (now %g)",
                      double(sd.time_step_max), double(sd.cfl));
    else
        std::snprintf(advice, sizeof advice,
                      "try a smaller solver.time_step.max (now %g s) or time_step.cfl (now %g), "
                      "or a larger solver.speed_of_sound",
                      double(sd.time_step_max), double(sd.cfl));
    // A gravity far beyond any planet's is more likely the cause than the step.
    char suspect[96] = "";
    const double g = glm::length(glm::dvec3(params_.gravity));
    if (g > kImplausibleGravity)
        std::snprintf(suspect, sizeof suspect,
                      "solver.gravity is %.3g m/s^2 (Earth's is 9.81): check it, or ", g);
    char msg[640];
    std::snprintf(msg, sizeof msg, "simulation blew up at step %ld, t = %.6f s: %s; %s%s",
                  stats_.steps, time_, what, suspect, advice);
    throw SimulationError(msg);
}

void Simulation::step(double dt_limit) {
    const ThreadCountScope threads(options_.threads);
    // A shaken tank: the step's accelerations in the tank's frame (boundary/tank_motion.hpp),
    // taken at the step's start like every force of the explicit step.
    if (def_.container.motion) {
        params_.gravity = effective_gravity(def_.container, def_.solver.gravity, time_);
        bodies_->set_gravity(params_.gravity);
    }
    if (def_.solver.is_dfsph())
        step_dfsph(dt_limit);
    else
        step_wcsph(dt_limit);
}

// Müller et al. 2003 / Becker & Teschner 2007: forces from the equation of state, symplectic
// Euler.
void Simulation::step_wcsph(double dt_limit) {
    refresh();
    if (step_start_observer_) step_start_observer_();
    start_load_balance();
    StageSeconds& t = stats_.stage_seconds;
    const NeighbourSets sets = neighbour_sets();
    MotionStats motion = timed(t.forces, [&] {
        const MotionStats forces =
            compute_accelerations(sets, params_, fluid_, true, bodies_->particle_forces_to_fill());
        // The force pass measured the accelerations before surface tension joined them.
        return add_surface_tension(sets) ? measure_motion(fluid_) : forces;
    });
    timed(t.coupling, [&] { bodies_->sum_fluid_forces(sets, params_, fluid_, body_adhesion_); });
    if (exchange_) {
        // The ghosts' part is done: the step goes on with the owned particles alone, and
        // every part takes the same step.
        timed(t.integrate, [&] { drop_ghosts(); });
        motion = over_all_parts(measure_motion(fluid_));
    }
    throw_if_diverged(motion);
    motion.max_speed = std::max(motion.max_speed, bodies_->max_surface_speed());
    const float dt =
        float(std::min<double>(choose_time_step(def_.solver, params_, motion), dt_limit));
    // Checked before anything can leave the domain: diverging particles must not simply be
    // counted as lost.
    throw_if_diverged(over_all_parts(timed(t.integrate, [&] { return integrate(dt, fluid_); })));
    if (params_.continuity) density_step_ = dt;       // the next refresh advances the density
    if (params_.viscosity_switch) switch_step_ = dt;  // and the switch's alphas
    finish_step(dt);
}

// Bender & Koschier 2017, Algorithm 2: the divergence-free solve of the velocities (at the
// start of the step here, after the neighbour search), the non-pressure forces, the time
// step, the constant-density solve of the predicted velocities, then the positions.
void Simulation::step_dfsph(double dt_limit) {
    // A limit of almost nothing is the rounding of earlier steps' float dt against the target
    // time: arrive there without a step (a density solve within it would have to remove the
    // present density error in no time).
    if (dt_limit < 1e-6 * double(def_.solver.time_step_max)) {
        time_ += dt_limit;
        return;
    }
    refresh();
    if (step_start_observer_) step_start_observer_();
    start_load_balance();
    StageSeconds& t = stats_.stage_seconds;
    const NeighbourSets sets = neighbour_sets();
    const DfsphDef& settings = def_.solver.dfsph;
    const float dt_before = last_dt_ > 0.0f ? last_dt_ : def_.solver.time_step_max;
    stats_.last_divergence_solve = timed(
        t.pressure, [&] { return solve_divergence(params_, dt_before, settings, fluid_, dfsph_); });
    stats_.divergence_iterations += stats_.last_divergence_solve.iterations;
    // Non-pressure accelerations: the WCSPH force loop's, every pressure zero.
    timed(t.forces, [&] {
        compute_non_pressure_accelerations(sets, params_, fluid_, dfsph_);
        add_surface_tension(sets);
    });
    if (exchange_) {
        // A ghost's acceleration lacks what lies beyond the halo, and only its owner's counts:
        // the density solve sets its velocity from the owner's anyway.
        for (size_t i = 0; i < fluid_.size(); ++i)
            if (is_ghost(i)) fluid_.ax[i] = fluid_.ay[i] = fluid_.az[i] = 0.0f;
    }
    MotionStats motion = over_all_parts(measure_motion(fluid_));
    throw_if_diverged(motion);
    motion.max_speed = std::max(motion.max_speed, bodies_->max_surface_speed());
    // Equal steps up to the limit (the next frame), never a sliver: a step of almost nothing
    // would have to remove the whole present density error within it.
    double step = choose_time_step(def_.solver, params_, motion);
    if (dt_limit < 1e30) step = dt_limit / std::max(1.0, std::ceil(dt_limit / step - 1e-6));
    const float dt = float(step);
    timed(t.integrate, [&] { add_accelerations(dt, fluid_); });
    const SolveStats density = timed(t.pressure, [&] {
        const SolveStats solve = solve_density(params_, dt, settings, fluid_, dfsph_);
        set_dfsph_pressures();
        return solve;
    });
    stats_.last_density_solve = density;
    stats_.density_iterations += density.iterations;
    stats_.max_solver_density_error = std::max(stats_.max_solver_density_error, density.mean_error);
    timed(t.coupling, [&] { bodies_->sum_fluid_forces(sets, params_, fluid_, body_adhesion_); });
    if (exchange_) timed(t.integrate, [&] { drop_ghosts(); });  // as in step_wcsph
    throw_if_diverged(
        over_all_parts(timed(t.integrate, [&] { return advance_positions(dt, fluid_); })));
    finish_step(dt);
}

void Simulation::set_adhesion(float beta) {
    params_.adhesion = beta;
    body_adhesion_.resize(def_.bodies.size());
    for (size_t k = 0; k < def_.bodies.size(); ++k)
        body_adhesion_[k] = def_.bodies[k].adhesion.value_or(beta);
}

bool Simulation::add_surface_tension(const NeighbourSets& sets) {
    // Split over processes: a ghost's values lack what lies beyond the halo unless it is
    // within a support radius of an owned particle, and these passes read the neighbours'
    // neighbours. CSF weighs them by their rest volumes and reads no density: its ghosts take
    // their owners' gradients and normals as they are found.
    if (params_.csf_tension()) {
        const GhostUpdate update = [this](std::initializer_list<float*> arrays) {
            exchange_->update_ghosts(arrays);
        };
        compute_surface_normals(sets, params_, fluid_, normals_, exchange_ ? &update : nullptr);
        add_csf_accelerations(sets, params_, normals_, fluid_);
        return true;
    }
    if (params_.akinci_tension()) {
        // Akinci's volumes and K_ij read densities: every ghost takes its owner's first.
        if (exchange_) exchange_->update_ghosts({fluid_.density.data()});
        // The colour gradient feeds the curvature term only, which gamma scales.
        if (params_.surface_tension > 0.0f)
            compute_colour_gradients(sets, params_, fluid_, normals_);
        add_akinci_accelerations(sets, params_, body_adhesion_, normals_, fluid_);
        return true;
    }
    return false;  // Müller's is in the force pass; or none
}

// p = kappa rho^2 from the kappa the solvers applied this step; the boundary particles get
// rho0 and zero pressure, so that the pressure coupling's term, p_i / rho_i^2 + p_b / rho_b^2,
// is kappa_i: the bodies feel the opposite of the boundary impulses.
void Simulation::set_dfsph_pressures() {
    for (size_t i = 0; i < fluid_.size(); ++i)
        fluid_.pressure[i] = dfsph_.applied[i] * fluid_.density[i] * fluid_.density[i];
    for (BoundaryParticles* b : {&boundary_, &bodies_->particles_to_update()}) {
        std::fill(b->pressure.begin(), b->pressure.end(), 0.0f);
        std::fill(b->density.begin(), b->density.end(), params_.rest_density);
    }
}

// What both methods do after the fluid has moved: the safety net, the emitters, the bodies,
// the clock.
void Simulation::finish_step(float dt) {
    StageSeconds& t = stats_.stage_seconds;
    timed(t.integrate, [&] {
        stats_.wall_corrections +=
            keep_inside(def_.container, def_.obstacles, 0.1f * params_.spacing, fluid_);
        add_container_impulse(dt);
        const size_t before = fluid_.size();
        first_new_id_ = fluid_.next_id;
        for (auto& e : emitters_) e.emit(time_, dt, fluid_);
        if (exchange_) keep_own_new_particles(before);
        if (def_.solver.is_dfsph()) dfsph_.resize(fluid_.size());  // new particles: kappa 0
        // New particles come in at rest density: a jet's particle, with no neighbours, is at
        // zero pressure.
        if (params_.continuity) carried_density_.resize(fluid_.size(), params_.rest_density);
        if (params_.viscosity_switch) switch_alpha_.resize(fluid_.size(), params_.switch_alpha_min);
    });
    timed(t.coupling, [&] { bodies_->advance(time_, dt, fluid_, params_.spacing); });
    time_ += dt;
    last_dt_ = dt;
    ++stats_.steps;
    stats_.dt_min = std::min(stats_.dt_min, double(dt));
    stats_.dt_max = std::max(stats_.dt_max, double(dt));
    mark_stale();
}

glm::dvec3 Simulation::fluid_momentum() const {
    const FluidState& f = fluid_;
    const size_t n = f.size();
    const double m = f.mass;
    if (exchange_) {
        // The owned particles' share, summed over all parts.
        auto owned = [&](const ParticleFloats& v) {
            return exchange_->sum_over_parts(
                deterministic_sum(n, [&](size_t i) { return is_ghost(i) ? 0.0 : double(v[i]); }));
        };
        return {m * owned(f.vx), m * owned(f.vy), m * owned(f.vz)};
    }
    return {m * deterministic_sum(n, [&](size_t i) { return double(f.vx[i]); }),
            m * deterministic_sum(n, [&](size_t i) { return double(f.vy[i]); }),
            m * deterministic_sum(n, [&](size_t i) { return double(f.vz[i]); })};
}

void Simulation::start_load_balance() {
    if (def_.output.loads) momentum_at_step_start_ = fluid_momentum();
}

// Newton's second law for the fluid over the step, dP = (M g + F_walls + F_bodies) dt, where
// every pair force between fluid particles cancels: what the walls and obstacles (and the
// safety net, which is theirs) did to the fluid is what is left, and the fluid did the
// opposite to them. The bodies' share is the reaction of the force pressure coupling puts on
// them; impulse coupling's contacts act after this balance (RigidBodies::advance), so they
// are not in it. g is the step's (in a shaken tank, the tank frame's g - a).
void Simulation::add_container_impulse(float dt) {
    if (!def_.output.loads) return;
    const double owned = double(fluid_.size());  // the ghosts have gone
    const double mass =
        double(fluid_.mass) * (exchange_ ? exchange_->sum_over_parts(owned) : owned);
    glm::dvec3 on_fluid_by_bodies(0.0);
    if (bodies_->method() == CouplingMethod::Pressure)
        for (size_t k = 0; k < bodies_->size(); ++k) on_fluid_by_bodies -= bodies_->fluid_force(k);
    const glm::dvec3 change = fluid_momentum() - momentum_at_step_start_;
    const glm::dvec3 on_fluid_by_walls =
        change - (mass * glm::dvec3(params_.gravity) + on_fluid_by_bodies) * double(dt);
    stats_.container_impulse -= on_fluid_by_walls;
}

std::vector<double> Simulation::probe_values() {
    refresh();
    return read_probes(def_, params_, cells_grid_, fluid_cells_, fluid_);
}

double Simulation::surface_height_at(float x, float z, HeightMode mode) {
    refresh();
    return read_surface_height(def_, params_, cells_grid_, fluid_cells_, fluid_, x, z, mode);
}

}  // namespace buoy
