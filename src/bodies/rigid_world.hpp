#pragma once
#include "base/state_stream.hpp"
// Rigid-body dynamics through Bullet: integration, rotation and contacts between bodies and
// with the container and the obstacles. The fluid enters only as a force and torque per
// body per step (pressure coupling) or as impulses (impulse coupling). Bullet's headers stay
// in rigid_world.cpp.
#include <memory>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

struct BodyState {
    glm::vec3 position{0.0f};  // centre of mass
    glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 velocity{0.0f};
    glm::vec3 angular_velocity{0.0f};

    // Velocity of the body's material point at world position p.
    glm::vec3 velocity_at(glm::vec3 p) const;
};

class RigidWorld {
  public:
    explicit RigidWorld(const WorldDef& def);
    ~RigidWorld();
    RigidWorld(const RigidWorld&) = delete;
    RigidWorld& operator=(const RigidWorld&) = delete;

    size_t size() const;
    const BodyState& state(size_t body) const { return states_[body]; }
    float mass(size_t body) const;  // 0 for a fixed body
    // Dynamic and no longer held in a step that starts at `time`.
    bool moves(size_t body, double time) const;
    // World-frame inverse inertia tensor (zero for a fixed or held body).
    glm::mat3 inverse_inertia(size_t body, double time) const;

    // Force and torque (about the centre of mass) acting during the next step only.
    void add_force(size_t body, glm::dvec3 force, glm::dvec3 torque);
    // Changes the body's velocities now by a linear impulse and an angular impulse about the
    // centre of mass (nothing for a fixed or held body).
    void add_impulse(size_t body, glm::dvec3 linear, glm::dvec3 angular, double time);

    // Puts a body at `position` with its orientation kept and no velocity; a held body is
    // released from `time` on.
    void teleport(size_t body, glm::vec3 position, double time);

    // Gravity from the next step on, for every body (asleep or not: Bullet's world-wide
    // setting skips inactive ones).
    void set_gravity(glm::vec3 gravity);
    // Advances the bodies from `time` by dt (gravity, the forces added, contacts).
    void step(double time, float dt);

    // Each body's Bullet pose, velocities, interpolation state and sleep timer, and its hold
    // (the checkpoint's part: io/checkpoint.hpp). Bullet's contact manifolds are not saved;
    // they rebuild from the poses, and the shipped scenes resume bit for bit (a body resting in
    // lasting contact with another could differ by rounding, as the cached points warm-start
    // Bullet's contact solver).
    void save(StateWriter& out) const;
    void restore(StateReader& in);

  private:
    struct Bullet;
    std::unique_ptr<Bullet> bullet_;
    std::vector<BodyDef> defs_;
    std::vector<BodyState> states_;
    // Rotation from each body's principal axes (Bullet's body frame) to the scene's body
    // frame; identity for spheres and boxes.
    std::vector<glm::quat> principal_;
    void read_states();
};

}  // namespace buoy
