// Opaque scene geometry: floor, obstacles and bodies lit by one directional light, and the
// container's edges as lines.
#include "render/shaders/shader_sources.hpp"

namespace buoy::shaders {

const char* const kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_view_projection;
out vec3 v_world;
void main() {
    v_world = a_position;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

const char* const kSceneFragment = R"(#version 330 core
in vec3 v_world;
uniform vec3 u_colour;
uniform int u_shading;       // 0 unlit (lines), 1 lit, 2 lit with a checker (the floor)
uniform float u_checker;     // checker square [m]
uniform vec3 u_light_world;  // towards the light
uniform vec3 u_eye;
out vec4 o_colour;
void main() {
    if (u_shading == 0) { o_colour = vec4(u_colour, 1.0); return; }
    // Faceted normal from the screen derivatives: no normals to store for any mesh.
    vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
    vec3 v = normalize(u_eye - v_world);
    if (dot(n, v) < 0.0) n = -n;
    vec3 colour = u_colour;
    if (u_shading == 2) {
        vec2 q = floor(v_world.xz / u_checker);
        colour *= mod(q.x + q.y, 2.0) < 0.5 ? 1.0 : 0.82;
    }
    float diffuse = 0.3 + 0.7 * max(dot(n, u_light_world), 0.0);
    float specular = u_shading == 1 ? 0.3 * pow(max(dot(n, normalize(u_light_world + v)), 0.0), 60.0) : 0.0;
    o_colour = vec4(colour * diffuse + vec3(specular), 1.0);
}
)";

}  // namespace buoy::shaders
