#pragma once
// Reading rendered pixels back from OpenGL, as images want them: RGBA, top row first.
#include <vector>

#include <epoxy/gl.h>

namespace buoy {

// Reads the rectangle (x, y from the bottom left, as OpenGL counts) of `buffer` (GL_BACK,
// GL_COLOR_ATTACHMENT0, ...) of framebuffer `fbo` into `rgba`, top row first.
void read_pixels_top_down(GLuint fbo, GLenum buffer, int x, int y, int width, int height,
                          std::vector<unsigned char>& rgba);

}  // namespace buoy
