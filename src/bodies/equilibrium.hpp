#pragma once
// Where Archimedes says a body floats: the draft (depth of its lowest point below the free
// surface) at which it displaces its own mass. For reports and summaries.
#include <optional>

#include "buoy/scene.hpp"

namespace buoy {

// Draft [m] of a floating body in a fluid of density rho_f; none for a body as dense as the
// fluid or denser, and for a mesh (its draft depends on its shape and attitude). A sphere
// solves (d/R)^2 (3 - d/R) / 4 = rho_s / rho_f (the volume of a spherical cap); a box is taken
// upright: d = H rho_s / rho_f.
inline std::optional<double> floating_draft(const BodyDef& body, double rho_f) {
    const double ratio = double(body.density) / rho_f;
    if (!(ratio < 1.0) || body.shape == BodyShape::Mesh) return std::nullopt;
    if (body.shape == BodyShape::Box) return ratio * double(body.size.y);
    double lo = 0.0, hi = 2.0;  // d / R; the cap fraction grows monotonically on [0, 2]
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (mid * mid * (3.0 - mid) / 4.0 < ratio ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi) * double(body.radius);
}

}  // namespace buoy
