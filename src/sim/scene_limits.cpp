#include "sim/scene_limits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "base/human_bytes.hpp"
#include "sim/simulation.hpp"

namespace buoy {

double lattice_count(const Aabb& box, float s) {
    double n = 1.0;
    for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::round(double(box.extent()[a]) / s));
    return n;
}

// The machine's physical memory: the budget of a world given none.
double physical_memory_bytes() {
    return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

// Refuses scenes that could not fit in memory or in 32-bit particle indices, before any
// particle is allocated.
FluidParticleBound fluid_particle_bound(const WorldDef& def) {
    FluidParticleBound bound;
    for (const auto& b : def.fluid)
        bound.blocks += lattice_count(b.box, def.solver.particle_spacing);
    for (size_t k = 0; k < def.emitters.size(); ++k) {
        bound.nozzles += double(def.emitters[k].max_particles);
        if (def.emitters[k].max_particles > def.emitters[bound.largest_nozzle].max_particles)
            bound.largest_nozzle = k;
    }
    return bound;
}

double split_share(double particles, size_t parts) {
    if (parts <= 1) return 1.0;
    const double n = std::max(1.0, particles / double(parts));
    // k bisections cut a region on at most k faces (six at most).
    const double faces = std::min(6.0, std::ceil(std::log2(double(parts))));
    const double halo = std::pow(1.0 + 4.8 / std::cbrt(n), faces) - 1.0;
    return std::min(1.0, 1.1 * (1.0 + halo) / double(parts));
}

void check_scene_size(const WorldDef& def, const GridGeometry& grid, int layers, double budget,
                      size_t parts) {
    const float s = def.solver.particle_spacing;
    const FluidParticleBound bound = fluid_particle_bound(def);
    const double fluid = bound.total();
    double boundary = 0.0;
    {
        const glm::vec3 e = def.container.box.extent();
        double inner = 1.0, outer = 1.0;
        for (int a = 0; a < 3; ++a) {
            inner *= std::max(1.0, std::round(double(e[a]) / s));
            outer *= std::max(1.0, std::round(double(e[a]) / s)) + 2.0 * layers;
        }
        boundary += outer - inner;
        for (const auto& o : def.obstacles) boundary += lattice_count(o.box, s);
    }
    const double cells = double(grid.nx) * double(grid.ny) * double(grid.nz);
    // DFSPH: its arrays and the step's pairs (PairGradients), about the neighbours in a
    // sphere of the support radius, with room for the arrays' growth. WCSPH: the density
    // pass's record of the pair walk (PairVisitLog), a byte per candidate vector (about 5 bytes
    // a particle held in seed20k), with the same room.
    const double f = def.solver.support_factor;
    const double pair_bytes =
        1.5 * 4.19 * f * f * f * double(PairGradients::Block::kGradientFloats * sizeof(float));
    constexpr double kVisitLogBytes = 8.0;
    const double method_bytes =
        def.solver.is_dfsph()
            ? double(DfsphState::bytes_per_particle + 3 * sizeof(float)) + pair_bytes
            : kVisitLogBytes;
    // Pressure walls: a wall particle's arrays and its fluid pairs (half a sphere, at most).
    const double wall_dfsph_bytes =
        def.solver.is_dfsph() && def.solver.dfsph.pressure_walls
            ? double(DfsphState::Walls::bytes_per_particle) + 0.5 * pair_bytes
            : 0.0;
    // Bodies: `layers` shells of surface samples (a sample's body-frame position and mass
    // besides its wall arrays), at most their bounding sphere's surface or its whole lattice.
    double body_samples = 0.0, largest_body_samples = 0.0;
    size_t largest_body = 0;
    for (size_t k = 0; k < def.bodies.size(); ++k) {
        const double r = double(def.bodies[k].bounding_radius()) / s;
        const double n = std::min(4.19 * r * r * r, double(layers) * 12.57 * r * r) + 1.0;
        body_samples += n;
        if (n > largest_body_samples) largest_body_samples = n, largest_body = k;
    }
    constexpr double kBytesPerBodySample = double(kBytesPerWallParticle) + 16.0;
    // Probes: a definition and a row of values each.
    constexpr double kBytesPerProbe = 256.0;
    const double fluid_bytes =
        fluid * (double(bytes_per_fluid_particle(def.solver)) + method_bytes);
    const double wall_bytes = boundary * (double(kBytesPerWallParticle) + wall_dfsph_bytes);
    const double body_bytes = body_samples * (kBytesPerBodySample + wall_dfsph_bytes);
    const double probe_bytes = double(def.probes.size()) * kBytesPerProbe;
    // Per cell: the fluid's and the walls' cell ranges, the sort's cursors and, with bodies,
    // theirs (4 bytes each). A split world's parts start on the whole grid, and trim it to a
    // window after the first exchange, which moves nearly all of a part's particles (it made
    // every parts-th cell's) as 32-byte records, sent and received.
    const double cell_bytes = 4.0 * (def.bodies.empty() ? 3.0 : 4.0);
    const double share = split_share(fluid, parts);
    const double first_exchange =
        parts > 1 ? 2.0 * 32.0 * share * fluid * double(parts - 1) / double(parts) : 0.0;
    const double bytes = share * fluid_bytes + first_exchange + cells * cell_bytes + wall_bytes +
                         body_bytes + probe_bytes;
    boundary += body_samples;
    char count[64];
    std::snprintf(count, sizeof count, "%.3g", fluid + boundary);
    char spacing[32];
    std::snprintf(spacing, sizeof spacing, "%g", double(s));
    const std::string where = def.source + ": solver.particle_spacing: " + spacing;
    // The key to blame is the part of the scene that needs most: the nozzles' budgets, the
    // bodies or the probes rather than the spacing when they are most of it.
    std::string particles_where = where;
    const double nozzle_share = fluid > 0.0 ? fluid_bytes * bound.nozzles / fluid : 0.0;
    const double largest =
        std::max({fluid_bytes - nozzle_share, wall_bytes, nozzle_share, body_bytes, probe_bytes});
    if (largest == nozzle_share && bound.nozzles > 0.0)
        particles_where =
            def.source + ": emitters[" + std::to_string(bound.largest_nozzle) +
            "].max_particles: " + std::to_string(def.emitters[bound.largest_nozzle].max_particles) +
            " (the nozzles' budgets)";
    else if (largest == body_bytes && body_samples > 0.0)
        particles_where = def.source + ": bodies[" + std::to_string(largest_body) + "]: body \"" +
                          def.bodies[largest_body].name + "\" (" +
                          std::to_string(def.bodies.size()) +
                          " bodies' surface samples at solver.particle_spacing " + spacing + ")";
    else if (largest == probe_bytes && !def.probes.empty())
        particles_where = def.source + ": probes: " + std::to_string(def.probes.size()) + " probes";
    if (fluid + boundary > kMaxParticles)
        throw SceneError(particles_where + " gives " + count +
                         " particles, beyond the 2e9 this build supports");
    // The sort's cell keys are ints (assign_keys in sph/grid.cpp).
    if (cells > kMaxParticles) {
        char grid_cells[64];
        std::snprintf(grid_cells, sizeof grid_cells, "%.3g", cells);
        throw SceneError(where + " gives a grid of " + grid_cells +
                         " cells, beyond the 2e9 this build supports");
    }
    if (bytes > budget && parts > 1)
        throw SceneError(particles_where + ": the scene needs " + count +
                         " particles, and one of " + std::to_string(parts) + " processes about " +
                         human_bytes(bytes) + ", more than a process's memory budget of " +
                         human_bytes(budget));
    if (bytes > budget)
        throw SceneError(particles_where + ": the scene needs " + count + " particles and about " +
                         human_bytes(bytes) + ", more than the memory budget of " +
                         human_bytes(budget));
}

// The kernels' constants (1/h^9 at worst) and the particle mass in float: a spacing of 1e-9 m
// in a container small enough to pass check_scene_size makes them infinite or zero, and the run
// would be NaN from its first step.
void check_float_range(const WorldDef& def, const FluidParams& params) {
    const KernelConstants& k = params.kernel;
    bool normal = std::isnormal(params.mass);
    for (float c :
         {k.h2, k.poly6, k.poly6_grad, k.spiky, k.spiky_grad, k.visc, k.visc_lap, k.cubic})
        normal = normal && std::isnormal(c);
    if (normal) return;
    char what[200];
    std::snprintf(what, sizeof what,
                  ": solver.particle_spacing: %g (with solver.rest_density %g) gives a support "
                  "radius of %g m and a particle mass of %g kg, beyond float's range",
                  double(def.solver.particle_spacing), double(def.solver.rest_density), double(k.h),
                  double(params.mass));
    throw SceneError(def.source + what);
}

}  // namespace buoy
