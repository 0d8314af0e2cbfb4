#pragma once
// What the renderer draws of one moment of a world, copied out of it so that the solver
// can go on while the copy is drawn (the viewer double-buffers these).
#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

class Simulation;
struct FluidState;

struct FrameSnapshot {
    // Per particle, interleaved for the vertex buffer: x, y, z, speed, density, pressure.
    static constexpr int kFloatsPerParticle = 6;
    std::vector<float> particles;
    // The bodies' surfaces at their poses.
    std::vector<glm::vec3> body_vertices;
    std::vector<unsigned> body_triangles;
    Aabb container;
    bool open_top = true;
    std::vector<Aabb> obstacles;
    float particle_radius = 0.01f;  // half the spacing [m]
    float rest_density = 1000.0f;
    double time = 0.0;
    long steps = 0;
    double mean_density_error = 0.0;
    // A shaken tank's displacement at `time` (boundary/tank_motion.hpp): the world simulates
    // in the tank's frame, and the renderer draws that frame moved by this, so the tank is
    // seen to shake.
    glm::vec3 tank_offset{0.0f};

    size_t particle_count() const { return particles.size() / kFloatsPerParticle; }
};

// Copies the world's current state into `out`, reusing its memory.
void capture_snapshot(const Simulation& world, FrameSnapshot& out);
// The same with the particles of `fluid` in place of the world's own (a run split over
// processes: the whole fluid, gathered).
void capture_snapshot(const Simulation& world, const FluidState& fluid, FrameSnapshot& out);

}  // namespace buoy
