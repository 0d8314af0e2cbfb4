#pragma once
// A camera that orbits a target point: yaw and pitch about it, a distance from it. y is up.
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "buoy/scene.hpp"

namespace buoy {

struct OrbitCamera {
    glm::vec3 target{0.5f, 0.3f, 0.25f};
    float yaw_degrees = 30.0f;    // about y, 0 looks along -z
    float pitch_degrees = 25.0f;  // above the horizontal, positive looks down
    float distance = 2.0f;        // [m]
    float fov_y_degrees = 40.0f;

    // Frames the box (a container) from the front, slightly above and to the side.
    static OrbitCamera framing(const Aabb& box);

    glm::vec3 eye() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    float near_plane() const { return 0.02f * distance; }
    float far_plane() const { return 20.0f * distance; }

    // Mouse control: drag in degrees, pan in fractions of the distance, zoom as a factor.
    void orbit(float yaw_delta, float pitch_delta);
    void pan(float right, float up);
    void zoom(float factor);
};

}  // namespace buoy
