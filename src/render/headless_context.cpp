#include "render/headless_context.hpp"

#include <cstdio>
#include <string>

#include "render/render_error.hpp"

namespace buoy {
namespace {

std::string egl_error(const char* what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
    return std::string("offscreen rendering: ") + what + " failed (EGL error " + code + ")";
}

}  // namespace

HeadlessContext::HeadlessContext() {
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
        throw RenderError(
            "offscreen rendering: EGL has no surfaceless platform (install Mesa's libegl1 and "
            "libgl1-mesa-dri)");
    display_ =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) throw RenderError(egl_error("eglGetPlatformDisplay"));
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw RenderError(egl_error("eglInitialize"));
    if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError(egl_error("eglBindAPI(OpenGL)"));
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    // No config: the context draws only into framebuffer objects (EGL_KHR_no_config_context).
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT)
        throw RenderError(egl_error("creating an OpenGL 3.3 core context"));
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
        throw RenderError(egl_error("eglMakeCurrent"));
}

HeadlessContext::~HeadlessContext() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
}

}  // namespace buoy
