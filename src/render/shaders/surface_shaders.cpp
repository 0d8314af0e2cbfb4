// The screen-space fluid surface: depth filter and composite (van der Laan, Green & Sainz
// 2009; normals from the smaller one-sided difference as in Truong & Yuksel 2018).
#include "render/shaders/shader_sources.hpp"

namespace buoy::shaders {

namespace {

// Sky colour for a world direction (also the reflection the water shows).
const char* const kSkyFunction = R"(
vec3 sky(vec3 dir) {
    vec3 horizon = vec3(0.78, 0.85, 0.92);
    vec3 zenith = vec3(0.30, 0.52, 0.80);
    vec3 ground = vec3(0.36, 0.35, 0.33);
    if (dir.y < 0.0) return mix(horizon, ground, clamp(-dir.y * 4.0, 0.0, 1.0));
    return mix(horizon, zenith, clamp(dir.y * 1.6, 0.0, 1.0));
}
)";

}  // namespace

const char* const kFullscreenVertex = R"(#version 330 core
out vec2 v_uv;
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    v_uv = p;
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// One direction of a separable bilateral filter: a Gaussian in screen space whose width is a
// fixed world radius, times a Gaussian in depth so that the silhouette against farther fluid
// is kept.
const char* const kBilateralDepthFilterFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_depth;
uniform vec2 u_step;               // one texel along the filter's direction
uniform float u_world_radius;      // [m]
uniform float u_pixels_per_metre;  // at unit distance: P11 * H / 2
uniform float u_depth_falloff;     // [1/m]
out float o_depth;
void main() {
    float d0 = texture(u_depth, v_uv).r;
    if (d0 <= 0.0) { o_depth = 0.0; return; }
    float radius = clamp(u_world_radius * u_pixels_per_metre / d0, 1.0, 24.0);
    // At most 12 taps a side, spread over the radius: the cost stays bounded up close.
    int taps = min(int(ceil(radius)), 12);
    float spacing = radius / float(taps);
    float sigma = 0.5 * radius;
    float sum = 0.0, weights = 0.0;
    for (int i = -taps; i <= taps; ++i) {
        float x = float(i) * spacing;
        float d = texture(u_depth, v_uv + x * u_step).r;
        if (d <= 0.0) continue;
        float dz = (d - d0) * u_depth_falloff;
        float w = exp(-x * x / (2.0 * sigma * sigma) - dz * dz);
        sum += d * w;
        weights += w;
    }
    o_depth = sum / weights;
}
)";

std::string surface_composite_fragment() {
    return std::string(R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_depth;        // filtered eye depth [m], 0: no fluid
uniform sampler2D u_thickness;    // [m]
uniform sampler2D u_scene_colour;
uniform sampler2D u_scene_depth;  // window depth of the opaque scene
uniform mat4 u_projection;
uniform mat4 u_inverse_view;
uniform vec2 u_texel;
uniform int u_mode;               // 0 full, 1 normals, 2 depth
uniform vec2 u_depth_range;       // eye depths shown white and black in the depth view
uniform float u_near;
uniform float u_far;
uniform vec3 u_light_eye;
uniform vec3 u_absorption;        // Beer's law coefficients [1/m]
uniform vec3 u_water_colour;
uniform float u_edge_depth;       // [m]
out vec4 o_colour;
)") + kSkyFunction +
           R"(
vec3 eye_position(vec2 uv, float d) {
    vec2 ndc = uv * 2.0 - 1.0;
    return vec3(ndc.x * d / u_projection[0][0], ndc.y * d / u_projection[1][1], -d);
}
float scene_eye_depth(vec2 uv) {
    float z = texture(u_scene_depth, uv).r * 2.0 - 1.0;
    return 2.0 * u_near * u_far / (u_far + u_near - z * (u_far - u_near));
}
// The central difference on smooth surface; at an edge (the two sides differ in depth by more
// than u_edge_depth) the smaller of the two one-sided differences, so that edges do not bend
// the normal.
vec3 difference(vec2 offset, vec3 p) {
    float dp = texture(u_depth, v_uv + offset).r;
    float dm = texture(u_depth, v_uv - offset).r;
    vec3 forward = eye_position(v_uv + offset, dp) - p;
    vec3 backward = p - eye_position(v_uv - offset, dm);
    if (dp <= 0.0) return backward;
    if (dm <= 0.0) return forward;
    if (abs(forward.z - backward.z) < u_edge_depth) return 0.5 * (forward + backward);
    return abs(forward.z) < abs(backward.z) ? forward : backward;
}
void main() {
    vec3 scene = texture(u_scene_colour, v_uv).rgb;
    float d = texture(u_depth, v_uv).r;
    bool fluid = d > 0.0 && d < scene_eye_depth(v_uv);
    if (!fluid) {
        o_colour = vec4(u_mode == 0 ? scene : vec3(0.0), 1.0);
        return;
    }
    vec3 p = eye_position(v_uv, d);
    vec3 n = normalize(cross(difference(vec2(u_texel.x, 0.0), p),
                             difference(vec2(0.0, u_texel.y), p)));
    if (u_mode == 1) { o_colour = vec4(n * 0.5 + 0.5, 1.0); return; }
    if (u_mode == 2) {
        float g = 1.0 - clamp((d - u_depth_range.x) / (u_depth_range.y - u_depth_range.x), 0.0, 1.0);
        o_colour = vec4(vec3(0.1 + 0.9 * g), 1.0);
        return;
    }
    float thickness = texture(u_thickness, v_uv).r;
    vec3 v = normalize(-p);
    float fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);  // Schlick, water F0
    vec3 reflected = sky((u_inverse_view * vec4(reflect(-v, n), 0.0)).xyz);
    vec2 refracted_uv = clamp(v_uv + n.xy * 0.01 * min(thickness / 0.1, 1.0), 0.0, 1.0);
    vec3 behind = texture(u_scene_colour, refracted_uv).rgb;
    vec3 transmitted = exp(-u_absorption * thickness);
    vec3 refracted = behind * transmitted + u_water_colour * (1.0 - transmitted);
    vec3 h = normalize(u_light_eye + v);
    float specular = 0.35 * pow(max(dot(n, h), 0.0), 60.0);
    o_colour = vec4(mix(refracted, reflected, fresnel) + vec3(specular), 1.0);
}
)";
}

std::string sky_fragment() {
    return std::string(R"(#version 330 core
in vec2 v_uv;
uniform mat4 u_inverse_view_projection;
uniform vec3 u_eye;
out vec4 o_colour;
)") + kSkyFunction +
           R"(
void main() {
    vec4 far = u_inverse_view_projection * vec4(v_uv * 2.0 - 1.0, 1.0, 1.0);
    o_colour = vec4(sky(normalize(far.xyz / far.w - u_eye)), 1.0);
}
)";
}

const char* const kCopyFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_source;
out vec4 o_colour;
void main() { o_colour = vec4(texture(u_source, v_uv).rgb, 1.0); }
)";

}  // namespace buoy::shaders
