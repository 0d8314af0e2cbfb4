#pragma once
// The SIMD sums run over particles in blocks, one dispatch to the chosen target per block, the
// blocks shared out to threads (a particle's sums do not depend on its block or thread).
#include <algorithm>
#include <cstddef>

namespace buoy {

constexpr size_t kSimdBlock = 64;

// Calls block(begin, end) over [0, n) in blocks of kSimdBlock particles, on all threads.
template <class Block>
void for_each_particle_block(size_t n, Block&& block) {
    const long blocks = long((n + kSimdBlock - 1) / kSimdBlock);
#pragma omp parallel for schedule(static)
    for (long b = 0; b < blocks; ++b) {
        const size_t begin = size_t(b) * kSimdBlock;
        block(begin, std::min(n, begin + kSimdBlock));
    }
}

}  // namespace buoy
