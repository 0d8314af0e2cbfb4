#pragma once
// Fluid particles as structure of arrays: one flat array per component, so the neighbour
// loops stream contiguous memory (particles are kept sorted by grid cell).
#include <cstdint>
#include <vector>

#include "base/padded_vector.hpp"
#include "base/resize_with_headroom.hpp"

namespace buoy {

struct FluidState {
    ParticleFloats x, y, z;            // position [m]
    ParticleFloats vx, vy, vz;         // velocity [m/s]
    ParticleFloats ax, ay, az;         // acceleration [m/s^2]
    ParticleFloats density;            // [kg/m^3]
    ParticleFloats pressure;           // [Pa]
    std::vector<uint32_t> id;          // stable identity across the re-sorting
    std::vector<uint16_t> neighbours;  // fluid + boundary neighbours within h (self excluded)
    float mass = 0.0f;                 // uniform particle mass [kg]
    uint32_t next_id = 0;

    size_t size() const { return x.size(); }

    void reserve(size_t n) {
        for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &density, &pressure})
            a->reserve(n);
        id.reserve(n);
        neighbours.reserve(n);
    }

    void add(float px, float py, float pz, float ux, float uy, float uz) {
        x.push_back(px), y.push_back(py), z.push_back(pz);
        vx.push_back(ux), vy.push_back(uy), vz.push_back(uz);
        ax.push_back(0.0f), ay.push_back(0.0f), az.push_back(0.0f);
        density.push_back(0.0f), pressure.push_back(0.0f);
        id.push_back(next_id++);
        neighbours.push_back(0);
    }

    void resize(size_t n) {
        for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &ax, &ay, &az, &density, &pressure})
            resize_with_headroom(*a, n);
        resize_with_headroom(id, n);
        resize_with_headroom(neighbours, n);
    }

    // Bytes held per particle by the arrays above (for reports).
    static constexpr size_t bytes_per_particle =
        11 * sizeof(float) + sizeof(uint32_t) + sizeof(uint16_t);
};

// Static boundary particles: position and rest mass psi_b = rho0 V_b (Akinci et al. 2012,
// eq. 5), sorted by cell once. Their density and pressure are summed and derived each step
// like the fluid's (dynamic boundary particles, Crespo et al. 2007).
struct BoundaryParticles {
    ParticleFloats x, y, z;
    ParticleFloats psi;       // rho0 * V_b [kg]
    ParticleFloats density;   // [kg/m^3]
    ParticleFloats pressure;  // [Pa]

    size_t size() const { return x.size(); }
};

// Boundary particles of the rigid bodies (Akinci et al. 2012, sec. 4): like the static ones,
// plus the velocity of the body's surface at each particle and the body it belongs to.
// Re-sorted by cell every step, as the bodies move.
struct BodyBoundary {
    BoundaryParticles particles;
    ParticleFloats vx, vy, vz;   // [m/s]
    std::vector<uint32_t> body;  // index into WorldDef::bodies

    size_t size() const { return particles.size(); }
};

}  // namespace buoy
