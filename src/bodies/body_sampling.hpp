#pragma once
// Boundary particles on a rigid body, in the body's own frame (Akinci et al. 2012, sec. 3.1:
// bodies are sampled like the walls and enter the fluid sums like them).
//
// As for the container, a body is sampled in as many layers as the support radius needs
// (boundary_layers), each particle carrying the rest mass of the volume it stands for, so a
// fluid particle next to the surface sees a full support and the fluid settles one half
// spacing off the true surface: the displaced volume is the body's own.
#include <glm/vec3.hpp>
#include <vector>

#include "base/padded_vector.hpp"
#include "buoy/scene.hpp"

namespace buoy {

struct BodySamples {
    std::vector<glm::vec3> local;  // positions relative to the centre of mass, body frame
    ParticleFloats psi;            // rho0 V_b [kg]
};

// Sphere: concentric shells at R - (l + 1/2) s, each evenly covered by a Fibonacci lattice of
// about area / s^2 points. Box: the outer layers of a lattice of about one spacing fitted to
// the edges (as for obstacles). Mesh: the points of a lattice of one spacing inside the
// surface and less than `layers` spacings deep.
BodySamples sample_body(const BodyDef& body, float spacing, int layers, float lattice_mass);

}  // namespace buoy
