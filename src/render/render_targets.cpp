#include "render/render_targets.hpp"

#include <string>
#include <vector>

#include "render/read_pixels.hpp"
#include "render/render_error.hpp"

namespace buoy {
namespace {

GLuint make_texture(int width, int height, GLenum internal_format, GLenum format, GLenum type,
                    GLenum filter) {
    GLuint texture = 0;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal_format), width, height, 0, format, type, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GLint(filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GLint(filter));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return texture;
}

GLuint make_framebuffer(const char* name, std::initializer_list<GLuint> colours, GLuint depth,
                        bool depth_is_renderbuffer = false) {
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    std::vector<GLenum> buffers;
    for (GLuint c : colours) {
        const GLenum attachment = GL_COLOR_ATTACHMENT0 + GLenum(buffers.size());
        glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, c, 0);
        buffers.push_back(attachment);
    }
    if (depth && depth_is_renderbuffer)
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    else if (depth)
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
    if (buffers.empty())
        glDrawBuffer(GL_NONE);
    else
        glDrawBuffers(GLsizei(buffers.size()), buffers.data());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw RenderError(std::string("framebuffer '") + name + "' is incomplete (status 0x" +
                          std::to_string(status) + ")");
    return fbo;
}

void delete_textures(std::initializer_list<GLuint*> textures) {
    for (GLuint* t : textures)
        if (*t) glDeleteTextures(1, t), *t = 0;
}

void delete_framebuffers(std::initializer_list<GLuint*> fbos) {
    for (GLuint* f : fbos)
        if (*f) glDeleteFramebuffers(1, f), *f = 0;
}

}  // namespace

void RenderTargets::resize(int new_width, int new_height, int new_surface_width,
                           int new_surface_height) {
    if (new_width == width && new_height == height && new_surface_width == surface_width &&
        new_surface_height == surface_height)
        return;
    release();
    width = new_width;
    height = new_height;
    surface_width = new_surface_width;
    surface_height = new_surface_height;
    const int sw = surface_width, sh = surface_height;
    scene_colour = make_texture(width, height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_LINEAR);
    scene_depth =
        make_texture(width, height, GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_FLOAT, GL_NEAREST);
    scene_fbo = make_framebuffer("scene", {scene_colour}, scene_depth);

    sphere_depth = make_texture(sw, sh, GL_R32F, GL_RED, GL_FLOAT, GL_NEAREST);
    glGenRenderbuffers(1, &sphere_depth_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, sphere_depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, sw, sh);
    depth_fbo = make_framebuffer("sphere depth", {sphere_depth}, sphere_depth_buffer, true);
    for (int k = 0; k < 2; ++k) {
        filtered[k] = make_texture(sw, sh, GL_R32F, GL_RED, GL_FLOAT, GL_NEAREST);
        filter_fbo[k] = make_framebuffer("depth filter", {filtered[k]}, 0);
    }
    thickness = make_texture(sw, sh, GL_R16F, GL_RED, GL_FLOAT, GL_LINEAR);
    thickness_depth =
        make_texture(sw, sh, GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_FLOAT, GL_NEAREST);
    thickness_fbo = make_framebuffer("thickness", {thickness}, thickness_depth);

    splat_colour = make_texture(width, height, GL_RGBA16F, GL_RGBA, GL_FLOAT, GL_NEAREST);
    splat_normal = make_texture(width, height, GL_RGBA16F, GL_RGBA, GL_FLOAT, GL_NEAREST);
    splat_depth =
        make_texture(width, height, GL_DEPTH_COMPONENT24, GL_DEPTH_COMPONENT, GL_FLOAT, GL_NEAREST);
    splat_fbo = make_framebuffer("splat", {splat_colour, splat_normal}, splat_depth);
}

void RenderTargets::release() {
    delete_framebuffers(
        {&scene_fbo, &depth_fbo, &filter_fbo[0], &filter_fbo[1], &thickness_fbo, &splat_fbo});
    delete_textures({&scene_colour, &scene_depth, &sphere_depth, &filtered[0], &filtered[1],
                     &thickness, &thickness_depth, &splat_colour, &splat_normal, &splat_depth});
    if (sphere_depth_buffer)
        glDeleteRenderbuffers(1, &sphere_depth_buffer), sphere_depth_buffer = 0;
    width = height = surface_width = surface_height = 0;
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
    colour_ = make_texture(width, height, GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, GL_NEAREST);
    fbo_ = make_framebuffer("offscreen output", {colour_}, 0);
}

OffscreenTarget::~OffscreenTarget() {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (colour_) glDeleteTextures(1, &colour_);
}

void OffscreenTarget::read_pixels(std::vector<unsigned char>& rgba) const {
    read_pixels_top_down(fbo_, GL_COLOR_ATTACHMENT0, 0, 0, width_, height_, rgba);
}

}  // namespace buoy
