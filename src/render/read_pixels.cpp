#include "render/read_pixels.hpp"

#include <algorithm>

namespace buoy {

void read_pixels_top_down(GLuint fbo, GLenum buffer, int x, int y, int width, int height,
                          std::vector<unsigned char>& rgba) {
    rgba.resize(size_t(width) * size_t(height) * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(buffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    // OpenGL's rows run bottom up.
    const size_t row = size_t(width) * 4;
    for (int r = 0; r < height / 2; ++r) {
        unsigned char* a = rgba.data() + size_t(r) * row;
        std::swap_ranges(a, a + row, rgba.data() + size_t(height - 1 - r) * row);
    }
}

}  // namespace buoy
