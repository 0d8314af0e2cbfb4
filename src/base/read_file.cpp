#include "base/read_file.hpp"

#include <algorithm>
#include <fstream>

namespace buoy {

ReadFile read_file(const std::string& path, std::string& bytes, size_t max_bytes) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return ReadFile::cannot_open;
    std::string text;
    // In chunks, so that neither a file's claimed size nor an endless device sets the
    // allocation: one byte past the limit is enough to refuse it.
    constexpr size_t kChunk = size_t(1) << 20;
    while (in) {
        const size_t had = text.size();
        const size_t want = std::min(kChunk, max_bytes + 1 - had);
        text.resize(had + want);
        in.read(text.data() + had, std::streamsize(want));
        text.resize(had + size_t(in.gcount()));
        if (text.size() > max_bytes) {
            bytes.clear();
            return ReadFile::too_large;
        }
    }
    bytes = std::move(text);
    return ReadFile::ok;
}

}  // namespace buoy
