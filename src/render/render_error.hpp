#pragma once
#include <stdexcept>

namespace buoy {

// OpenGL could not be set up or a GL object failed (no EGL, a shader that does not compile,
// an incomplete framebuffer). The message says which and why.
class RenderError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace buoy
