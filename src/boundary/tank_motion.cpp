#include "boundary/tank_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace buoy {
namespace {

// The phase omega (t - start), held at the ends of the shaking: 0 before it, the last phase
// after it (a multiple of pi, where the tank is at rest).
double phase(const TankMotionDef& m, double t) {
    const double tau = std::max(0.0, t - m.start);
    const double end = m.cycles ? *m.cycles / m.frequency : tau;
    return m.angular_frequency() * std::min(tau, end);
}

}  // namespace

// A step that begins as the shaking ends feels none of it.
bool tank_shaking(const TankMotionDef& m, double t) {
    return t >= m.start && (!m.cycles || t < m.start + *m.cycles / m.frequency);
}

double first_sloshing_frequency(double length, double depth, double gravity) {
    const double k = std::numbers::pi / length;
    return std::sqrt(gravity * k * std::tanh(k * depth)) / (2.0 * std::numbers::pi);
}

glm::dvec3 tank_displacement(const TankMotionDef& m, double t) {
    return m.amplitude * (1.0 - std::cos(phase(m, t))) * m.axis;
}

glm::dvec3 tank_velocity(const TankMotionDef& m, double t) {
    if (!tank_shaking(m, t)) return glm::dvec3(0.0);
    return m.amplitude * m.angular_frequency() * std::sin(phase(m, t)) * m.axis;
}

glm::dvec3 tank_acceleration(const TankMotionDef& m, double t) {
    if (!tank_shaking(m, t)) return glm::dvec3(0.0);
    const double w = m.angular_frequency();
    return m.amplitude * w * w * std::cos(phase(m, t)) * m.axis;
}

glm::vec3 effective_gravity(const ContainerDef& container, glm::vec3 gravity, double t) {
    if (!container.motion) return gravity;
    return glm::vec3(glm::dvec3(gravity) - tank_acceleration(*container.motion, t));
}

}  // namespace buoy
