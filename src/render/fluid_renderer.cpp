#include "render/fluid_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

#include "bodies/body_surface.hpp"
#include "render/shaders/shader_sources.hpp"

namespace buoy {
namespace {

constexpr std::array<const char*, 6> kViewNames{"full",  "normals", "depth",
                                                "speed", "density", "pressure"};

// Light from above, front and left, in world space.
const glm::vec3 kLightWorld = glm::normalize(glm::vec3(-0.4f, 1.0f, 0.6f));

// Water: Beer's law coefficients per colour channel [1/m] (red absorbed most) and the
// colour light takes on deep inside.
const glm::vec3 kAbsorption{6.0f, 2.0f, 0.9f};
const glm::vec3 kWaterColour{0.06f, 0.30f, 0.52f};

// Depth filter: screen radius of a world-space disc of this many particle radii, applied in
// this many x-then-y rounds.
constexpr float kFilterRadius = 4.0f;
constexpr int kFilterRounds = 2;

void push_quad(std::vector<glm::vec3>& v, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    v.insert(v.end(), {a, b, c, a, c, d});
}

void push_edges(std::vector<glm::vec3>& v, const Aabb& box) {
    for (int axis = 0; axis < 3; ++axis)
        for (int corner = 0; corner < 4; ++corner) {
            glm::vec3 a = box.min;
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            if (corner & 1) a[u] = box.max[u];
            if (corner & 2) a[w] = box.max[w];
            glm::vec3 b = a;
            b[axis] = box.max[axis];
            v.push_back(a);
            v.push_back(b);
        }
}

}  // namespace

std::optional<RenderView> parse_render_view(const std::string& name) {
    for (size_t k = 0; k < kViewNames.size(); ++k)
        if (name == kViewNames[k]) return RenderView(k);
    return std::nullopt;
}

const char* render_view_name(RenderView view) {
    return kViewNames[size_t(view)];
}

std::string render_view_choices() {
    std::string out;
    for (const char* name : kViewNames) out += (out.empty() ? "" : ", ") + std::string(name);
    return out;
}

FluidRenderer::FluidRenderer()
    : sphere_depth_("sphere depth", shaders::kSphereSpriteVertex,
                    shaders::sphere_depth_fragment().c_str()),
      thickness_("thickness", shaders::kSphereSpriteVertex, shaders::thickness_fragment().c_str()),
      bilateral_("depth filter", shaders::kFullscreenVertex,
                 shaders::kBilateralDepthFilterFragment),
      composite_("surface composite", shaders::kFullscreenVertex,
                 shaders::surface_composite_fragment().c_str()),
      splat_visibility_("splat visibility", shaders::kSphereSpriteVertex,
                        shaders::splat_visibility_fragment().c_str()),
      splat_attribute_("splat attributes", shaders::kSphereSpriteVertex,
                       shaders::splat_attribute_fragment().c_str()),
      splat_resolve_("splat resolve", shaders::kFullscreenVertex, shaders::kSplatResolveFragment),
      scene_("scene", shaders::kSceneVertex, shaders::kSceneFragment),
      sky_("sky", shaders::kFullscreenVertex, shaders::sky_fragment().c_str()),
      copy_("copy", shaders::kFullscreenVertex, shaders::kCopyFragment) {
    glGenVertexArrays(1, &empty_vao_);
    glGenVertexArrays(1, &particle_vao_);
    glGenBuffers(1, &particle_vbo_);
    glGenVertexArrays(1, &scene_vao_);
    glGenBuffers(1, &scene_vbo_);
    glBindVertexArray(scene_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, scene_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
    glBindVertexArray(0);
    for (auto& r : value_range_) r = {0.0f, 1.0f};
}

FluidRenderer::~FluidRenderer() {
    glDeleteBuffers(1, &particle_vbo_);
    glDeleteBuffers(1, &scene_vbo_);
    glDeleteVertexArrays(1, &particle_vao_);
    glDeleteVertexArrays(1, &scene_vao_);
    glDeleteVertexArrays(1, &empty_vao_);
}

void FluidRenderer::upload(const FrameSnapshot& snapshot) {
    particle_count_ = snapshot.particle_count();
    particle_radius_ = snapshot.particle_radius;
    tank_offset_ = snapshot.tank_offset;
    glBindBuffer(GL_ARRAY_BUFFER, particle_vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(snapshot.particles.size() * sizeof(float)),
                 snapshot.particles.data(), GL_STREAM_DRAW);
    // Colour ranges of the particle views: speed from 0, density and pressure over what the
    // frame holds (density at least +-1 % about the rest density).
    float lo[3] = {0.0f, snapshot.rest_density * 0.99f, 0.0f};
    float hi[3] = {0.05f, snapshot.rest_density * 1.01f, 1.0f};
    for (size_t i = 0; i < particle_count_; ++i) {
        const float* p = &snapshot.particles[i * FrameSnapshot::kFloatsPerParticle];
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[3 + k]);
            hi[k] = std::max(hi[k], p[3 + k]);
        }
    }
    lo[0] = 0.0f;
    for (int k = 0; k < 3; ++k) value_range_[k] = {lo[k], hi[k]};

    std::vector<glm::vec3> v;
    const Aabb& c = snapshot.container;
    const glm::vec3 e = c.extent();
    const float margin = 1.5f * std::max(e.x, e.z);
    const float y = c.min.y - 0.5f * snapshot.particle_radius;
    floor_first_ = 0;
    push_quad(v, {c.min.x - margin, y, c.min.z - margin}, {c.max.x + margin, y, c.min.z - margin},
              {c.max.x + margin, y, c.max.z + margin}, {c.min.x - margin, y, c.max.z + margin});
    floor_count_ = int(v.size());
    checker_ = std::max(e.x, e.z) / 8.0f;
    obstacle_first_ = int(v.size());
    TriangleMesh obstacles;  // the same boxes container.vtu writes
    for (const Aabb& o : snapshot.obstacles) obstacles.append_box(o, 0);
    for (uint32_t index : obstacles.triangles) v.push_back(obstacles.vertices[index]);
    obstacle_count_ = int(v.size()) - obstacle_first_;
    body_first_ = int(v.size());
    for (unsigned index : snapshot.body_triangles) v.push_back(snapshot.body_vertices[index]);
    body_count_ = int(v.size()) - body_first_;
    edge_first_ = int(v.size());
    push_edges(v, c);
    edge_count_ = int(v.size()) - edge_first_;
    glBindBuffer(GL_ARRAY_BUFFER, scene_vbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(glm::vec3)), v.data(),
                 GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void FluidRenderer::draw_fullscreen() const {
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void FluidRenderer::draw_scene(const glm::mat4& world_view, const glm::mat4& view,
                               const glm::mat4& projection, const OrbitCamera& camera) {
    glBindFramebuffer(GL_FRAMEBUFFER, targets_.scene_fbo);
    glViewport(0, 0, targets_.width, targets_.height);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    sky_.use();
    sky_.set("u_inverse_view_projection", glm::inverse(projection * view));
    sky_.set("u_eye", camera.eye());
    draw_fullscreen();

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    scene_.use();
    // The floor stays in the world; the rest is in the tank's frame (render()).
    scene_.set("u_view_projection", projection * world_view);
    scene_.set("u_light_world", kLightWorld);
    scene_.set("u_eye", camera.eye() + tank_offset_);
    scene_.set("u_checker", checker_);
    glBindVertexArray(scene_vao_);
    scene_.set("u_shading", 2);
    scene_.set("u_colour", glm::vec3(0.62f, 0.60f, 0.56f));
    glDrawArrays(GL_TRIANGLES, floor_first_, floor_count_);
    scene_.set("u_view_projection", projection * view);
    scene_.set("u_eye", camera.eye());
    scene_.set("u_shading", 1);
    scene_.set("u_colour", glm::vec3(0.55f, 0.55f, 0.58f));
    glDrawArrays(GL_TRIANGLES, obstacle_first_, obstacle_count_);
    scene_.set("u_colour", glm::vec3(0.92f, 0.42f, 0.12f));  // bodies: orange, unlike water
    glDrawArrays(GL_TRIANGLES, body_first_, body_count_);
    scene_.set("u_shading", 0);
    scene_.set("u_colour", glm::vec3(0.15f, 0.17f, 0.20f));
    glDrawArrays(GL_LINES, edge_first_, edge_count_);
}

void FluidRenderer::draw_sprites(const ShaderProgram& program, const glm::mat4& view,
                                 const glm::mat4& projection, int height, int value_attribute) {
    program.use();
    program.set("u_view", view);
    program.set("u_projection", projection);
    program.set("u_radius", particle_radius_);
    program.set("u_viewport_height", float(height));
    glBindVertexArray(particle_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, particle_vbo_);
    const GLsizei stride = FrameSnapshot::kFloatsPerParticle * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(
        1, 1, GL_FLOAT, GL_FALSE, stride,
        reinterpret_cast<const void*>(size_t(3 + value_attribute) * sizeof(float)));
    glEnable(GL_PROGRAM_POINT_SIZE);
    glDrawArrays(GL_POINTS, 0, GLsizei(particle_count_));
}

void FluidRenderer::draw_surface(const OrbitCamera& camera, const glm::mat4& view,
                                 const glm::mat4& projection, RenderView mode, GLuint target) {
    const int w = targets_.surface_width, h = targets_.surface_height;
    // 1. Nearest sphere depth.
    glBindFramebuffer(GL_FRAMEBUFFER, targets_.depth_fbo);
    glViewport(0, 0, w, h);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    draw_sprites(sphere_depth_, view, projection, h, 0);

    // 2. Bilateral filter, x then y.
    glDisable(GL_DEPTH_TEST);
    bilateral_.use();
    bilateral_.set("u_depth", 0);
    bilateral_.set("u_world_radius", kFilterRadius * particle_radius_);
    bilateral_.set("u_pixels_per_metre", projection[1][1] * 0.5f * float(h));
    bilateral_.set("u_depth_falloff", 1.0f / (2.0f * particle_radius_));
    glActiveTexture(GL_TEXTURE0);
    // Two rounds of x then y: one round of a separable bilateral filter leaves streaks.
    const glm::vec2 steps[2] = {{1.0f / float(w), 0.0f}, {0.0f, 1.0f / float(h)}};
    for (int pass = 0; pass < 2 * kFilterRounds; ++pass) {
        glBindFramebuffer(GL_FRAMEBUFFER, targets_.filter_fbo[pass % 2]);
        glBindTexture(GL_TEXTURE_2D,
                      pass == 0 ? targets_.sphere_depth : targets_.filtered[(pass + 1) % 2]);
        bilateral_.set("u_step", steps[pass % 2]);
        draw_fullscreen();
    }

    // 3. Thickness: additive, behind the opaque scene's depth (scaled to the surface size),
    // no depth writes.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, targets_.scene_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, targets_.thickness_fbo);
    glBlitFramebuffer(0, 0, targets_.width, targets_.height, 0, 0, w, h, GL_DEPTH_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, targets_.thickness_fbo);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    draw_sprites(thickness_, view, projection, h, 0);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDisable(GL_DEPTH_TEST);

    // 4. Composite over the scene, at the output's size.
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glViewport(0, 0, targets_.width, targets_.height);
    composite_.use();
    const GLuint inputs[4] = {targets_.filtered[1], targets_.thickness, targets_.scene_colour,
                              targets_.scene_depth};
    const char* names[4] = {"u_depth", "u_thickness", "u_scene_colour", "u_scene_depth"};
    for (int k = 0; k < 4; ++k) {
        glActiveTexture(GL_TEXTURE0 + GLenum(k));
        glBindTexture(GL_TEXTURE_2D, inputs[k]);
        composite_.set(names[k], k);
    }
    composite_.set("u_projection", projection);
    composite_.set("u_inverse_view", glm::inverse(view));
    composite_.set("u_texel", glm::vec2(1.0f / float(w), 1.0f / float(h)));
    composite_.set("u_mode", mode == RenderView::Normals ? 1 : mode == RenderView::Depth ? 2 : 0);
    composite_.set("u_depth_range", glm::vec2(0.6f * camera.distance, 1.4f * camera.distance));
    composite_.set("u_near", camera.near_plane());
    composite_.set("u_far", camera.far_plane());
    composite_.set("u_light_eye", glm::normalize(glm::vec3(view * glm::vec4(kLightWorld, 0.0f))));
    composite_.set("u_absorption", kAbsorption);
    composite_.set("u_water_colour", kWaterColour);
    composite_.set("u_edge_depth", 2.0f * particle_radius_);
    draw_fullscreen();
    glActiveTexture(GL_TEXTURE0);
}

void FluidRenderer::draw_splats(const glm::mat4& view, const glm::mat4& projection, RenderView mode,
                                GLuint target) {
    const int w = targets_.width, h = targets_.height;
    // 1. Visibility: the scene's depth, then the sprites' depth pushed back by the band.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, targets_.scene_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, targets_.splat_fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, targets_.splat_fbo);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    const int attribute = mode == RenderView::Speed ? 0 : mode == RenderView::Density ? 1 : 2;
    splat_visibility_.use();
    splat_visibility_.set("u_depth_band", 1.0f * particle_radius_);
    draw_sprites(splat_visibility_, view, projection, h, attribute);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

    // 2. Attributes: every sprite within the band adds its weighted colour and normal.
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    splat_attribute_.use();
    splat_attribute_.set("u_value_range", value_range_[attribute]);
    draw_sprites(splat_attribute_, view, projection, h, attribute);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glDisable(GL_DEPTH_TEST);

    // 3. Resolve over the scene.
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glViewport(0, 0, w, h);
    copy_.use();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, targets_.scene_colour);
    copy_.set("u_source", 0);
    draw_fullscreen();
    splat_resolve_.use();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, targets_.splat_colour);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, targets_.splat_normal);
    splat_resolve_.set("u_colour_sum", 0);
    splat_resolve_.set("u_normal_sum", 1);
    splat_resolve_.set("u_light_eye",
                       glm::normalize(glm::vec3(view * glm::vec4(kLightWorld, 0.0f))));
    draw_fullscreen();
    glActiveTexture(GL_TEXTURE0);
}

void FluidRenderer::render(const OrbitCamera& world_camera, RenderView view_mode, int width,
                           int height, GLuint target) {
    // The scene is in the tank's frame: a camera still in the world sees it moved by the
    // tank's displacement, as a camera moved the other way in the tank's frame does.
    OrbitCamera camera = world_camera;
    camera.target -= tank_offset_;
    targets_.resize(width, height, std::max(1, int(std::lround(surface_scale_ * float(width)))),
                    std::max(1, int(std::lround(surface_scale_ * float(height)))));
    const glm::mat4 view = camera.view();
    const glm::mat4 projection = camera.projection(float(width) / float(height));
    draw_scene(world_camera.view(), view, projection, camera);
    if (view_mode == RenderView::Full || view_mode == RenderView::Normals ||
        view_mode == RenderView::Depth)
        draw_surface(camera, view, projection, view_mode, target);
    else
        draw_splats(view, projection, view_mode, target);
    glBindVertexArray(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace buoy
