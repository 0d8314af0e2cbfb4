#pragma once
// The SIMD sums run over particles in blocks, one dispatch to the chosen target per block, the
// blocks shared out to threads (a particle's sums do not depend on its block or thread).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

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

// The x-columns of a pass in phase order and whether each is done, per calling thread (kept
// between passes: no allocation once warm). A pass marks its columns with its own generation,
// so nothing is cleared between passes.
struct ColumnSchedule {
    std::vector<long> order;                        // phase 0's columns, then phase 1's, ...
    std::unique_ptr<std::atomic<uint64_t>[]> done;  // the generation that finished column c
    long columns = 0;
    int phases = 0;
    uint64_t generation = 0;

    void wait_for(long c) const {
        for (int spins = 0; done[size_t(c)].load(std::memory_order_acquire) != generation;) {
            if (++spins < 4096)
                spin_pause();
            else
                std::this_thread::yield();  // more threads than cores: let the holder run
        }
    }
    void finish(long c) { done[size_t(c)].store(generation, std::memory_order_release); }
    static void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
};

// This thread's schedule for a pass over `columns` x-columns in `phases` phases, with a new
// generation.
inline ColumnSchedule& column_schedule(long columns, int phases) {
    thread_local ColumnSchedule s;
    if (s.columns != columns || s.phases != phases) {
        s.order.clear();
        for (long p = 0; p < phases; ++p)
            for (long c = p; c < columns; c += phases) s.order.push_back(c);
        if (s.columns < columns) {
            s.done.reset(new std::atomic<uint64_t>[size_t(columns)]);
            for (long c = 0; c < columns; ++c) s.done[size_t(c)].store(0);
            s.generation = 0;
        }
        s.columns = columns, s.phases = phases;
    }
    ++s.generation;
    return s;
}

// The first sorted index of x-column c (0 <= c <= nx: column nx's is the set's size).
inline uint32_t column_start(const GridGeometry& g, const CellRanges& cells, long c) {
    return cells.start[uint32_t(c) * uint32_t(g.ny) * uint32_t(g.nz)];
}

// Calls column(begin, end, c) for the index range [begin, end) of each x-column c of cells of
// a cell-sorted set that holds particles, in `phases` phases: column c in phase c mod phases.
// The symmetric fluid pair sums visit each pair from its lower index, whose neighbours above it
// lie in its own x-column or the next, so with 2 phases the columns of one phase never write
// into each other's; a wall visiting its fluid neighbours writes into the fluid's columns
// c - 1 ... c + 1, which 3 phases keep apart. Columns less than `phases` apart may write into
// the same particles, so a column waits for those of earlier phases beside it (not for the
// whole earlier phase: seed20k's dam fills 9 columns, which whole phases would share out 5
// and 4). Every particle then receives its shares in phase order, an order fixed by the grid
// alone, whatever the number of threads.
template <class Column>
void for_each_column_in_phases(const GridGeometry& g, const CellRanges& cells, int phases,
                               Column&& column) {
    ColumnSchedule& s = column_schedule(long(g.nx), phases);
    const long n = long(s.order.size());
    const long reach = phases - 1;  // columns closer than `phases` may share particles
    std::atomic<long> next{0};
#pragma omp parallel
    for (long k = next.fetch_add(1, std::memory_order_relaxed); k < n;
         k = next.fetch_add(1, std::memory_order_relaxed)) {
        const long c = s.order[size_t(k)];
        // The columns beside c of earlier phases come earlier in the order: another thread
        // holds each of them or has finished it.
        for (long b = std::max(0L, c - reach); b <= std::min(long(g.nx) - 1, c + reach); ++b)
            if (b % phases < c % phases) s.wait_for(b);
        const uint32_t begin = column_start(g, cells, c), end = column_start(g, cells, c + 1);
        if (begin < end) column(size_t(begin), size_t(end), c);
        s.finish(c);
    }
}

// Whether a cell-sorted set has particles in the x-columns [first, last) (clamped to the grid).
inline bool columns_hold_particles(const GridGeometry& g, const CellRanges& cells, long first,
                                   long last) {
    first = std::max(0L, first), last = std::min(long(g.nx), last);
    return first < last && column_start(g, cells, first) < column_start(g, cells, last);
}

}  // namespace buoy
