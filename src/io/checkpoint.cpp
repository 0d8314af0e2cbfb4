#include "io/checkpoint.hpp"

#include <cstring>
#include <stdexcept>

#include "base/human_bytes.hpp"
#include "base/read_file.hpp"
#include "base/state_stream.hpp"
#include "buoy/world.hpp"

namespace buoy {
namespace {

// The file's first 8 bytes; the last two digits are the format's version.
// 02: loads.csv's length, and the container's impulse in the run's statistics.
// 03: the probe means of output.probe_fps.
// 04: the continuity density in the world's state.
// 05: the viscosity switch's alphas in the world's state.
constexpr char kMagic[9] = "BUOYCK05";

}  // namespace

uint64_t fnv1a(std::string_view bytes) {
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string encode_checkpoint(const Checkpoint& c) {
    StateWriter out;
    for (int k = 0; k < 8; ++k) out.value(kMagic[k]);
    out.value(c.scene_fingerprint);
    out.array(c.frame_times);
    out.value(c.probes_bytes), out.value(c.bodies_bytes), out.value(c.loads_bytes);
    out.value(c.wall_seconds);
    out.block(c.probe_means);
    out.block(c.world);
    out.value(fnv1a(out.bytes()));  // checked first by decode_checkpoint
    return out.bytes();
}

Checkpoint decode_checkpoint(const std::string& bytes) {
    if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 6) != 0)
        throw std::runtime_error("not a Buoy checkpoint");
    if (std::memcmp(bytes.data(), kMagic, 8) != 0)
        throw std::runtime_error("a checkpoint of another version of Buoy (format " +
                                 bytes.substr(6, 2) + ", this build reads " + (kMagic + 6) + ")");
    // The checksum first: a damaged file must not pass for a state (a nozzle's budget of
    // 1e18 particles, say).
    uint64_t checksum = 0;
    if (bytes.size() < 8 + sizeof checksum) throw std::runtime_error("truncated");
    const size_t body = bytes.size() - sizeof checksum;
    std::memcpy(&checksum, bytes.data() + body, sizeof checksum);
    const std::string_view all(bytes);
    if (checksum != fnv1a(all.substr(0, body)))
        throw std::runtime_error("damaged or truncated (its checksum does not match)");
    StateReader in(all.substr(8, body - 8));
    Checkpoint c;
    try {
        in.value(c.scene_fingerprint);
        in.array(c.frame_times);
        in.value(c.probes_bytes), in.value(c.bodies_bytes), in.value(c.loads_bytes);
        in.value(c.wall_seconds);
        in.block(c.probe_means);
        in.block(c.world);
    } catch (const std::runtime_error&) {
        throw std::runtime_error("truncated");
    }
    if (!in.at_end()) throw std::runtime_error("bytes after its end");
    if (c.frame_times.empty()) throw std::runtime_error("no frames");
    return c;
}

Checkpoint read_checkpoint_file(const std::string& path) {
    std::string bytes;
    const double room = available_memory_bytes();
    switch (read_file(path, bytes, size_t(room))) {
        case ReadFile::ok:
            break;
        case ReadFile::cannot_open:
            throw std::runtime_error("cannot read it");
        case ReadFile::too_large:
            throw std::runtime_error("larger than the " + human_bytes(room) +
                                     " of memory available");
    }
    return decode_checkpoint(bytes);
}

}  // namespace buoy
