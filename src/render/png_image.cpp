#include "render/png_image.hpp"

#include <stdexcept>
#include <string>

#include <stb_image_write.h>

#include "io/atomic_file.hpp"

namespace buoy {
namespace {

void append(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

}  // namespace

void write_png(const std::string& path, const unsigned char* rgba, int width, int height) {
    std::string bytes;
    if (!stbi_write_png_to_func(append, &bytes, width, height, 4, rgba, width * 4))
        throw std::runtime_error(path + ": PNG encoding failed");
    write_file_atomically(path, bytes);
}

}  // namespace buoy
