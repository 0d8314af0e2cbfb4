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
// 06: the pieces of a split run's checkpoint.
constexpr char kMagic[9] = "BUOYCK06";
// A piece's first 8 bytes (CheckpointPiece), versioned alike.
constexpr char kPieceMagic[9] = "BUOYCP01";

// The bytes between the magic and the checksum, once both are checked. Throws
// std::runtime_error (what is wrong) otherwise.
std::string_view checked_body(const std::string& bytes, const char* magic, const char* what) {
    if (bytes.size() < 8 || std::memcmp(bytes.data(), magic, 6) != 0)
        throw std::runtime_error(std::string("not a Buoy ") + what);
    if (std::memcmp(bytes.data(), magic, 8) != 0)
        throw std::runtime_error(std::string("a ") + what + " of another version of Buoy (format " +
                                 bytes.substr(6, 2) + ", this build reads " + (magic + 6) + ")");
    // The checksum first: a damaged file must not pass for a state (a nozzle's budget of
    // 1e18 particles, say).
    uint64_t checksum = 0;
    if (bytes.size() < 8 + sizeof checksum) throw std::runtime_error("truncated");
    const size_t body = bytes.size() - sizeof checksum;
    std::memcpy(&checksum, bytes.data() + body, sizeof checksum);
    const std::string_view all(bytes);
    if (checksum != fnv1a(all.substr(0, body)))
        throw std::runtime_error("damaged or truncated (its checksum does not match)");
    return all.substr(8, body - 8);
}

// The file's bytes, at most the memory available.
std::string read_whole_file(const std::string& path) {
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
    return bytes;
}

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
    out.value(c.pieces), out.value(c.piece_set);
    out.value(fnv1a(out.bytes()));  // checked first by decode_checkpoint
    return out.bytes();
}

Checkpoint decode_checkpoint(const std::string& bytes) {
    StateReader in(checked_body(bytes, kMagic, "checkpoint"));
    Checkpoint c;
    try {
        in.value(c.scene_fingerprint);
        in.array(c.frame_times);
        in.value(c.probes_bytes), in.value(c.bodies_bytes), in.value(c.loads_bytes);
        in.value(c.wall_seconds);
        in.block(c.probe_means);
        in.block(c.world);
        in.value(c.pieces), in.value(c.piece_set);
    } catch (const std::runtime_error&) {
        throw std::runtime_error("truncated");
    }
    if (!in.at_end()) throw std::runtime_error("bytes after its end");
    if (c.frame_times.empty()) throw std::runtime_error("no frames");
    if (c.piece_set > 1) throw std::runtime_error("a set of pieces other than 0 or 1");
    return c;
}

Checkpoint read_checkpoint_file(const std::string& path) {
    return decode_checkpoint(read_whole_file(path));
}

Checkpoint read_whole_checkpoint_file(const std::string& path) {
    Checkpoint c = read_checkpoint_file(path);
    if (c.pieces > 0)
        throw std::runtime_error("its particles are in the " + std::to_string(c.pieces) +
                                 " pieces of a split run's processes (parallel.output "
                                 "\"per_process\"): continue it with mpirun, on any number of "
                                 "processes");
    return c;
}

std::string checkpoint_piece_name(uint32_t piece, uint32_t piece_set) {
    return "checkpoint_p" + std::to_string(piece) + "_" + std::to_string(piece_set) + ".bin";
}

std::string encode_checkpoint_piece(const CheckpointPiece& p) {
    StateWriter out;
    for (int k = 0; k < 8; ++k) out.value(kPieceMagic[k]);
    out.value(p.scene_fingerprint), out.value(p.frames);
    out.value(p.piece), out.value(p.pieces);
    out.block(p.particles);
    out.value(fnv1a(out.bytes()));
    return out.bytes();
}

CheckpointPiece read_checkpoint_piece_file(const std::string& path) {
    const std::string bytes = read_whole_file(path);
    StateReader in(checked_body(bytes, kPieceMagic, "checkpoint piece"));
    CheckpointPiece p;
    try {
        in.value(p.scene_fingerprint), in.value(p.frames);
        in.value(p.piece), in.value(p.pieces);
        in.block(p.particles);
    } catch (const std::runtime_error&) {
        throw std::runtime_error("truncated");
    }
    if (!in.at_end()) throw std::runtime_error("bytes after its end");
    return p;
}

}  // namespace buoy
