#include "render/orbit_camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace buoy {

OrbitCamera OrbitCamera::framing(const Aabb& box) {
    OrbitCamera camera;
    const glm::vec3 extent = box.extent();
    camera.target = box.min + glm::vec3(0.5f, 0.4f, 0.5f) * extent;
    const float radius = 0.5f * glm::length(extent);
    // Far enough that the bounding sphere fits the vertical field of view, with a margin.
    const float half_fov = glm::radians(camera.fov_y_degrees) * 0.5f;
    camera.distance = 1.15f * radius / std::sin(half_fov);
    return camera;
}

glm::vec3 OrbitCamera::eye() const {
    const float yaw = glm::radians(yaw_degrees), pitch = glm::radians(pitch_degrees);
    const glm::vec3 back{std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                         std::cos(yaw) * std::cos(pitch)};
    return target + distance * back;
}

glm::mat4 OrbitCamera::view() const {
    return glm::lookAt(eye(), target, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::mat4 OrbitCamera::projection(float aspect) const {
    return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane(), far_plane());
}

void OrbitCamera::orbit(float yaw_delta, float pitch_delta) {
    yaw_degrees = std::fmod(yaw_degrees + yaw_delta, 360.0f);
    pitch_degrees = std::clamp(pitch_degrees + pitch_delta, -85.0f, 85.0f);
}

void OrbitCamera::pan(float right, float up) {
    const glm::mat4 v = view();
    const glm::vec3 right_axis{v[0][0], v[1][0], v[2][0]};
    const glm::vec3 up_axis{v[0][1], v[1][1], v[2][1]};
    target += distance * (right * right_axis + up * up_axis);
}

void OrbitCamera::zoom(float factor) {
    distance = std::clamp(distance * factor, 0.05f, 100.0f);
}

}  // namespace buoy
