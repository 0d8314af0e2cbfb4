#include "bodies/body_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "boundary/box_sampling.hpp"

namespace buoy {
namespace {

void sample_sphere(float radius, float spacing, int layers, float lattice_mass, BodySamples& out) {
    constexpr double kPi = 3.14159265358979323846;
    const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
    const double s = spacing;
    for (int l = 0; l < layers; ++l) {
        const double r = double(radius) - (l + 0.5) * s;
        if (r <= 0.25 * s) {
            // Core smaller than a particle: one particle for what is left of the ball.
            const double inner = std::max(0.0, double(radius) - l * s);
            if (inner > 0.0) {
                out.local.push_back(glm::vec3(0.0f));
                out.psi.push_back(
                    float(lattice_mass * (4.0 / 3.0) * kPi * inner * inner * inner / (s * s * s)));
            }
            break;
        }
        // The shell stands for the volume between r - s/2 and r + s/2.
        const double shell_volume =
            (4.0 / 3.0) * kPi * (std::pow(r + 0.5 * s, 3) - std::pow(r - 0.5 * s, 3));
        const int n = std::max(1, int(std::lround(4.0 * kPi * r * r / (s * s))));
        const float psi = float(lattice_mass * shell_volume / (double(n) * s * s * s));
        for (int k = 0; k < n; ++k) {
            // Fibonacci sphere: equal-area bands in y, golden-angle steps in longitude.
            const double y = 1.0 - 2.0 * (k + 0.5) / n;
            const double rho = std::sqrt(std::max(0.0, 1.0 - y * y));
            const double phi = golden_angle * k;
            out.local.push_back(glm::vec3(float(r * rho * std::cos(phi)), float(r * y),
                                          float(r * rho * std::sin(phi))));
            out.psi.push_back(psi);
        }
    }
}

void sample_box(glm::vec3 size, float spacing, int layers, float lattice_mass, BodySamples& out) {
    BoundaryParticles lattice;
    sample_box_obstacle(Aabb{-0.5f * size, 0.5f * size}, spacing, layers, lattice_mass, lattice);
    for (size_t i = 0; i < lattice.size(); ++i) {
        out.local.push_back(glm::vec3(lattice.x[i], lattice.y[i], lattice.z[i]));
        out.psi.push_back(lattice.psi[i]);
    }
}

// The points of a lattice of one spacing (aligned with the mesh's bounding box) inside the
// mesh and less than `layers` spacings deep.
void sample_mesh(const MeshShape& mesh, float spacing, int layers, float lattice_mass,
                 BodySamples& out) {
    glm::vec3 lo, hi;
    mesh.bounds(lo, hi);
    const glm::dvec3 lattice = mesh.sampling_lattice(spacing);
    const int n[3] = {int(lattice.x), int(lattice.y), int(lattice.z)};
    const glm::vec3 start =
        0.5f * (lo + hi) - 0.5f * spacing * glm::vec3(n[0] - 1, n[1] - 1, n[2] - 1);
    const float depth = float(layers) * spacing;
    for (int i = 0; i < n[0]; ++i)
        for (int j = 0; j < n[1]; ++j)
            for (int k = 0; k < n[2]; ++k) {
                const glm::vec3 p = start + spacing * glm::vec3(float(i), float(j), float(k));
                glm::vec3 normal;
                const float d = mesh.signed_distance(p, normal);
                if (d <= 0.0f && d > -depth) {
                    out.local.push_back(p);
                    out.psi.push_back(lattice_mass);
                }
            }
}

}  // namespace

BodySamples sample_body(const BodyDef& body, float spacing, int layers, float lattice_mass) {
    BodySamples out;
    if (body.shape == BodyShape::Sphere)
        sample_sphere(body.radius, spacing, layers, lattice_mass, out);
    else if (body.shape == BodyShape::Box)
        sample_box(body.size, spacing, layers, lattice_mass, out);
    else
        sample_mesh(*body.mesh, spacing, layers, lattice_mass, out);
    return out;
}

}  // namespace buoy
