#pragma once
// Boundary particles for axis-aligned boxes (the container and static obstacles).
//
// Walls are sampled on a lattice of about one particle spacing and as many layers as the
// support radius needs, so a fluid particle next to a wall (or in an edge or a corner) sees a
// full kernel support: the wall acts as frozen fluid. Each boundary particle carries the
// rest mass of its lattice cell, psi_b = rho0 V_b (Akinci et al. 2012, eq. 5). For a solid
// sampled through the whole support, Akinci's V_b = 1 / sum_k W_bk tends to exactly this cell
// volume; Akinci's formula itself is meant for single-layer surfaces and over-counts by 24 %
// on a wall two layers thick at h = 2 s (first fluid layer 4.5 % too dense), and under-counts
// in edges and corners, where the fluid then has zero pressure and is pushed into the wall.
#include "buoy/scene.hpp"
#include "sph/fluid_state.hpp"

namespace buoy {

// Layers of boundary particles needed to cover the support radius.
// A wall particle that a fluid particle can reach needs a complete support of its own, so
// the wall is about two supports thick (2 layers at h = 2 s).
int boundary_layers(float spacing, float support);

// `lattice_mass` is the fluid's particle mass for a cube of one spacing (the calibrated
// mass): each boundary particle gets lattice_mass * V_cell / spacing^3.

// Walls of the container just outside [min, max] (no lid when open_top).
void sample_container_walls(const ContainerDef& container, float spacing, int layers,
                            float lattice_mass, BoundaryParticles& out);
// A solid box: its outer `layers` shells, inside the box.
void sample_box_obstacle(const Aabb& box, float spacing, int layers, float lattice_mass,
                         BoundaryParticles& out);

}  // namespace buoy
