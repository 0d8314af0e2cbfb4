#pragma once
// A shaken tank, simulated in the tank's own frame. For a frame that translates without
// turning, Newton's law there is the inertial one with the frame's acceleration a(t) taken
// off every body's: x'' = f/m + g - a(t) (the d'Alembert force; e.g. Faltinsen & Timokha 2009,
// "Sloshing", ch. 2). So the walls, the obstacles and every output stay where the scene puts
// them, and the fluid and the bodies feel the effective gravity g - a(t).
#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

// The tank's displacement from its start position, its velocity and its acceleration at time t.
glm::dvec3 tank_displacement(const TankMotionDef& motion, double t);
glm::dvec3 tank_velocity(const TankMotionDef& motion, double t);
glm::dvec3 tank_acceleration(const TankMotionDef& motion, double t);

// The gravity felt in the tank's frame at time t: g - a(t); g itself for a still tank.
glm::vec3 effective_gravity(const ContainerDef& container, glm::vec3 gravity, double t);

// Whether the tank moves at t: from the start, up to but not at the end of the shaking.
bool tank_shaking(const TankMotionDef& motion, double t);

// Linear potential theory's first sloshing mode of a rectangular tank `length` long along the
// motion, filled to `depth`, under gravity g [Hz]: omega^2 = g k tanh(k h), k = pi / L (Lamb
// 1932, "Hydrodynamics", ch. IX; Faltinsen & Timokha 2009, "Sloshing", ch. 4).
double first_sloshing_frequency(double length, double depth, double gravity);

}  // namespace buoy
