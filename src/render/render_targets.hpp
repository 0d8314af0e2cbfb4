#pragma once
// The framebuffers the renderer's passes draw into, sized to the output.
#include <vector>

#include <epoxy/gl.h>

namespace buoy {

struct RenderTargets {
    int width = 0, height = 0;
    // The fluid surface's passes (sphere depth, filter, thickness) run at this size, a
    // fraction of the output's.
    int surface_width = 0, surface_height = 0;
    // Opaque scene: colour and depth (the depth is shared with the thickness pass).
    GLuint scene_fbo = 0, scene_colour = 0, scene_depth = 0;
    // Fluid surface: nearest sphere depth, two filter buffers, thickness.
    GLuint depth_fbo = 0, sphere_depth = 0, sphere_depth_buffer = 0;
    GLuint filter_fbo[2] = {0, 0}, filtered[2] = {0, 0};
    GLuint thickness_fbo = 0, thickness = 0, thickness_depth = 0;  // depth: the scene's, scaled
    // Splatting: visibility depth and the two attribute sums.
    GLuint splat_fbo = 0, splat_colour = 0, splat_normal = 0, splat_depth = 0;

    RenderTargets() = default;
    ~RenderTargets() { release(); }
    RenderTargets(const RenderTargets&) = delete;
    RenderTargets& operator=(const RenderTargets&) = delete;

    // (Re)creates every target when a size changed. Throws RenderError.
    void resize(int new_width, int new_height, int new_surface_width, int new_surface_height);
    void release();
};

// An RGBA8 framebuffer to render into offscreen and read back.
class OffscreenTarget {
  public:
    OffscreenTarget(int width, int height);  // throws RenderError
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;
    GLuint framebuffer() const { return fbo_; }
    int width() const { return width_; }
    int height() const { return height_; }
    // Pixels top row first, 4 bytes each (RGBA).
    void read_pixels(std::vector<unsigned char>& rgba) const;

  private:
    int width_, height_;
    GLuint fbo_ = 0, colour_ = 0;
};

}  // namespace buoy
