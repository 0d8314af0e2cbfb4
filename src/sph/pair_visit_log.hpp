#pragma once
// Which particles of each group reach each candidate vector of the symmetric fluid pair sums,
// as the WCSPH density pass found it, for the force pass of the same step: both walk the same
// groups over the same candidate vectors in the same order (sph/simd/simd_kernels-inl.h), and
// between the two nothing moves. The force pass then skips the vectors that hold no pair
// without loading them, and finds the distances only for the particles that have a pair
// there (seed20k: 69 % of the vectors, and 2.1 of a group's 4 particles in each).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace buoy {

struct PairVisitLog {
    // Per x-column: one byte per candidate vector of the column's groups, bit q set when the
    // group's particle q has a neighbour within h in it; `used` bytes written.
    struct Column {
        std::vector<uint8_t> bytes;
        size_t used = 0;
        // Room for `more` bytes after the used ones (none allocated once warm).
        uint8_t* room(size_t more) {
            if (bytes.size() < used + more) {
                const size_t size = used + more + (used + more) / 8;  // for the flow's growth
                bytes.reserve(size);  // reserve first: resize alone would double the capacity
                bytes.resize(size);
            }
            return bytes.data() + used;
        }
    };
    std::vector<Column> columns;
    // What the density pass that wrote every column ran on: the SIMD target (its group size),
    // the fluid's size and its positions' array. The world clears `valid` when the particles
    // move; a force pass reads the log only where all of it still holds.
    bool valid = false;
    int64_t target = 0;
    size_t particles = 0;
    const float* positions = nullptr;
    mutable size_t replays = 0;  // force passes that replayed it (for tests)

    size_t bytes_held() const {
        size_t total = 0;
        for (const Column& c : columns) total += c.bytes.capacity();
        return total;
    }
};

}  // namespace buoy
