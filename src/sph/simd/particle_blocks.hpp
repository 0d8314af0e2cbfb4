#pragma once
// The SIMD sums run over particles in blocks, one dispatch to the chosen target per block, the
// blocks shared out to threads (a particle's sums do not depend on its block or thread).
#include <algorithm>
#include <cstddef>

#include "sph/grid.hpp"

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

// The first sorted index of x-column c (0 <= c <= nx: column nx's is the set's size).
inline uint32_t column_start(const GridGeometry& g, const CellRanges& cells, long c) {
    return cells.start[uint32_t(c) * uint32_t(g.ny) * uint32_t(g.nz)];
}

// Calls column(begin, end, c) for the index range [begin, end) of each x-column c of cells of
// a cell-sorted set that holds particles, in `phases` phases, each on all threads: column c in
// phase c mod phases. The symmetric fluid pair sums visit each pair from its lower index,
// whose neighbours above it lie in its own x-column or the next, so with 2 phases the columns
// of one phase never write into each other's; a wall visiting its fluid neighbours writes into
// the fluid's columns c - 1 ... c + 1, which 3 phases keep apart. Every particle then receives
// its shares in an order fixed by the grid alone, whatever the number of threads.
template <class Column>
void for_each_column_in_phases(const GridGeometry& g, const CellRanges& cells, int phases,
                               Column&& column) {
    for (long phase = 0; phase < phases; ++phase) {
#pragma omp parallel for schedule(dynamic, 1)
        for (long c = phase; c < long(g.nx); c += phases) {
            const uint32_t begin = column_start(g, cells, c), end = column_start(g, cells, c + 1);
            if (begin < end) column(size_t(begin), size_t(end), c);
        }
    }
}

// Whether a cell-sorted set has particles in the x-columns [first, last) (clamped to the grid).
inline bool columns_hold_particles(const GridGeometry& g, const CellRanges& cells, long first,
                                   long last) {
    first = std::max(0L, first), last = std::min(long(g.nx), last);
    return first < last && column_start(g, cells, first) < column_start(g, cells, last);
}

}  // namespace buoy
