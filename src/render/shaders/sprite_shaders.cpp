// Particle sprites: the sphere depth and thickness passes of the fluid surface, and the
// three passes of particle splatting.
#include "render/shaders/shader_sources.hpp"

namespace buoy::shaders {

const char* const kSphereSpriteVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in float a_value;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_radius;
uniform float u_viewport_height;
out vec3 v_eye_centre;
out float v_value;
void main() {
    vec4 eye = u_view * vec4(a_position, 1.0);
    v_eye_centre = eye.xyz;
    v_value = a_value;
    gl_Position = u_projection * eye;
    // Projected diameter in pixels: 2 r * (P11 * H / 2) / distance.
    gl_PointSize = u_viewport_height * u_projection[1][1] * u_radius / max(-eye.z, 1e-4);
}
)";

namespace {

// The sphere under a sprite's pixel: its eye-space normal (discarding the corners), and the
// window depth of an eye-space point.
const char* const kSphereCommon = R"(#version 330 core
in vec3 v_eye_centre;
in float v_value;
uniform mat4 u_projection;
uniform float u_radius;
vec3 sphere_normal() {
    vec2 c = gl_PointCoord * 2.0 - 1.0;
    c.y = -c.y;
    float r2 = dot(c, c);
    if (r2 > 1.0) discard;
    return vec3(c, sqrt(1.0 - r2));
}
float window_depth(vec3 eye) {
    vec4 clip = u_projection * vec4(eye, 1.0);
    return clip.z / clip.w * 0.5 + 0.5;
}
)";

}  // namespace

std::string sphere_depth_fragment() {
    return std::string(kSphereCommon) + R"(
out float o_depth;  // eye-space distance along -z [m]; 0 where there is no fluid
void main() {
    vec3 eye = v_eye_centre + sphere_normal() * u_radius;
    gl_FragDepth = window_depth(eye);
    o_depth = -eye.z;
}
)";
}

std::string thickness_fragment() {
    return std::string(kSphereCommon) + R"(
out float o_thickness;  // summed additively: the fluid's thickness along the ray [m]
void main() {
    o_thickness = 2.0 * u_radius * sphere_normal().z;
}
)";
}

std::string splat_visibility_fragment() {
    return std::string(kSphereCommon) + R"(
uniform float u_depth_band;
// Depth only, pushed back by the band, so that the attribute pass blends every sprite within
// the band of the nearest surface (Adams et al. 2006, section 4).
void main() {
    vec3 eye = v_eye_centre + sphere_normal() * u_radius;
    eye.z -= u_depth_band;
    gl_FragDepth = window_depth(eye);
}
)";
}

std::string splat_attribute_fragment() {
    return std::string(kSphereCommon) + R"(
uniform vec2 u_value_range;
layout(location = 0) out vec4 o_colour;  // colour * weight, weight
layout(location = 1) out vec4 o_normal;  // normal * weight
// A blue-cyan-green-yellow-red ramp for the coloured particle views.
vec3 ramp(float t) {
    return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)),
                 0.0, 1.0);
}
void main() {
    vec3 n = sphere_normal();
    vec3 eye = v_eye_centre + n * u_radius;
    gl_FragDepth = window_depth(eye);
    float weight = n.z * n.z;  // falls to 0 at the sprite's rim
    float t = clamp((v_value - u_value_range.x) / max(u_value_range.y - u_value_range.x, 1e-12),
                    0.0, 1.0);
    o_colour = vec4(ramp(t) * weight, weight);
    o_normal = vec4(n * weight, weight);
}
)";
}

const char* const kSplatResolveFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_colour_sum;
uniform sampler2D u_normal_sum;
uniform vec3 u_light_eye;
out vec4 o_colour;
void main() {
    vec4 c = texture(u_colour_sum, v_uv);
    if (c.a <= 1e-4) discard;
    vec3 colour = c.rgb / c.a;
    vec3 n = normalize(texture(u_normal_sum, v_uv).xyz + vec3(0.0, 0.0, 1e-6));
    float diffuse = 0.35 + 0.65 * max(dot(n, u_light_eye), 0.0);
    vec3 h = normalize(u_light_eye + vec3(0.0, 0.0, 1.0));
    float specular = 0.25 * pow(max(dot(n, h), 0.0), 40.0);
    o_colour = vec4(colour * diffuse + vec3(specular), 1.0);
}
)";

}  // namespace buoy::shaders
