#include "render/frame_snapshot.hpp"

#include <cmath>

#include "bodies/body_surface.hpp"
#include "boundary/tank_motion.hpp"
#include "sim/simulation.hpp"

namespace buoy {

void capture_snapshot(const Simulation& world, FrameSnapshot& out) {
    capture_snapshot(world, world.fluid(), out);
}

void capture_snapshot(const Simulation& world, const FluidState& f, FrameSnapshot& out) {
    const size_t n = f.size();
    out.particles.resize(n * FrameSnapshot::kFloatsPerParticle);
    for (size_t i = 0; i < n; ++i) {
        float* p = &out.particles[i * FrameSnapshot::kFloatsPerParticle];
        p[0] = f.x[i];
        p[1] = f.y[i];
        p[2] = f.z[i];
        p[3] = std::sqrt(f.vx[i] * f.vx[i] + f.vy[i] * f.vy[i] + f.vz[i] * f.vz[i]);
        p[4] = f.density[i];
        p[5] = f.pressure[i];
    }
    TriangleMesh mesh = body_surfaces(world.bodies());
    out.body_vertices = std::move(mesh.vertices);
    out.body_triangles = std::move(mesh.triangles);
    out.container = world.def().container.box;
    out.open_top = world.def().container.open_top;
    out.obstacles.clear();
    for (const ObstacleDef& o : world.def().obstacles) out.obstacles.push_back(o.box);
    out.particle_radius = 0.5f * world.params().spacing;
    out.rest_density = world.params().rest_density;
    out.time = world.time();
    out.steps = world.stats().steps;
    out.mean_density_error = world.stats().last_density.mean_density_error;
    const auto& motion = world.def().container.motion;
    out.tank_offset = motion ? glm::vec3(tank_displacement(*motion, out.time)) : glm::vec3(0.0f);
}

}  // namespace buoy
