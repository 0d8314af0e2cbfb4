#pragma once
// `checkpoint.bin` in a run's output folder: what `buoy run --resume` needs to continue the
// run from its last written frame (README, "Headless runs"). Rewritten atomically after each
// frame, so whatever stops the run, it matches the frames and the CSV rows before it.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace buoy {

struct Checkpoint {
    uint64_t scene_fingerprint = 0;   // of the scene file's text (scene_fingerprint)
    std::vector<double> frame_times;  // of the frames written, in order
    uint64_t probes_bytes = 0;        // length of probes.csv at the checkpoint
    uint64_t bodies_bytes = 0;        // length of bodies.csv (0: the scene has no bodies)
    uint64_t loads_bytes = 0;         // length of loads.csv (0: output.loads is false)
    double wall_seconds = 0.0;        // of the run so far, earlier resumed parts included
    std::string probe_means;          // ProbeMeans::save (empty without output.probe_fps)
    std::string world;                // Simulation::save_state
    // A split run's checkpoint in pieces (parallel.output "per_process", docs/parallel.md):
    // `world` holds no particles, and each of `pieces` processes wrote its own in
    // checkpoint_piece_name(k, piece_set); 0 where `world` holds the whole fluid.
    uint32_t pieces = 0;
    uint32_t piece_set = 0;  // 0 or 1: frames alternate, so a set is kept until the next is whole
};

// One process's particles of a checkpoint in pieces, with what ties it to its checkpoint.
struct CheckpointPiece {
    uint64_t scene_fingerprint = 0;
    uint64_t frames = 0;  // Checkpoint::frame_times.size() of its checkpoint
    uint32_t piece = 0, pieces = 0;
    std::string particles;  // the process's own record of its particles
};

// `checkpoint_pK_S.bin` beside `checkpoint.bin`: piece K of set S.
std::string checkpoint_piece_name(uint32_t piece, uint32_t piece_set);

// FNV-1a, 64 bits: the checkpoint's checksum, and the scene file's fingerprint (any edit of
// the file changes it).
uint64_t fnv1a(std::string_view bytes);
inline uint64_t scene_fingerprint(const std::string& text) {
    return fnv1a(text);
}

std::string encode_checkpoint(const Checkpoint& c);
// Throws std::runtime_error (what is wrong, without the path) on bytes that are not a
// checkpoint of this version.
Checkpoint decode_checkpoint(const std::string& bytes);
// Reads the file, at most the memory available (available_memory_bytes), and decodes it.
// Throws std::runtime_error (what is wrong, without the path) when it cannot be read, is
// larger than that, or is not a checkpoint of this version.
Checkpoint read_checkpoint_file(const std::string& path);
// read_checkpoint_file for a reader of the whole fluid (a single process): throws as well
// where the checkpoint is in pieces.
Checkpoint read_whole_checkpoint_file(const std::string& path);

std::string encode_checkpoint_piece(const CheckpointPiece& p);
// Like read_checkpoint_file, for a piece.
CheckpointPiece read_checkpoint_piece_file(const std::string& path);

}  // namespace buoy
