#pragma once
// An OpenGL 3.3 core context with no window and no X server: EGL on Mesa's surfaceless
// platform (llvmpipe when there is no GPU). Rendering goes into framebuffer objects.
#include <epoxy/egl.h>

namespace buoy {

class HeadlessContext {
  public:
    // Creates the context and makes it current on this thread. Throws RenderError.
    HeadlessContext();
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

  private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace buoy
