#pragma once
// The SIMD sums run over particles in blocks, one dispatch to the chosen target per block, the
// blocks shared out to threads (a particle's sums do not depend on its block or thread).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include <omp.h>

#include "sph/grid.hpp"
#include "sph/spin_wait.hpp"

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

// One pass of a column schedule: column(begin, end, c) over the index range [begin, end) of
// each x-column c of a cell-sorted set (`cells`) that holds particles, in `phases` phases:
// column c in phase c mod phases. With `follows`, the pass adds into what the pass before it
// wrote, so its columns also wait for that pass's columns that write into the same particles.
template <class Column>
struct ColumnPass {
    const CellRanges* cells;
    int phases;
    bool follows;
    Column column;
};

template <class Column>
ColumnPass<Column> column_pass(const CellRanges& cells, int phases, Column&& column,
                               bool follows = false) {
    return {&cells, phases, follows, std::forward<Column>(column)};
}

// The most entries (a pass's x-column each) a schedule may have: PhaseClaims packs each end of
// a phase's range into 28 bits. 4 passes of 2^26 x-columns: a grid that long holds more wall
// particles than check_size in sim/simulation.cpp lets a scene have (2e9; 24 or more per x-slice).
constexpr size_t kMaxScheduleEntries = size_t(1) << 28;

// The columns of a schedule's passes in order (pass 0's phase 0, its phase 1, ..., then pass
// 1's) and whether each is done, per calling thread (kept between calls: no allocation once
// warm). A call marks its columns with its own generation, so nothing is cleared between calls.
struct ColumnSchedule {
    static constexpr int kMaxPasses = 4;
    std::vector<long> order;                        // pass * columns + column
    std::vector<uint32_t> segment_start;            // where each pass's phase begins in order,
                                                    // and order's size last
    std::unique_ptr<std::atomic<uint64_t>[]> done;  // the generation that finished an entry
    size_t capacity = 0;
    long columns = 0;
    int passes = 0;
    int phases[kMaxPasses] = {};
    uint64_t generation = 0;

    void wait_for(long entry) const {
        // (Yielding after a while: with more threads than cores the holder may need the CPU.)
        spin_until(
            [&] { return done[size_t(entry)].load(std::memory_order_acquire) == generation; },
            4096);
    }
    void finish(long entry) { done[size_t(entry)].store(generation, std::memory_order_release); }
};

// This thread's schedule for passes of `columns` x-columns in the given phases, with a new
// generation.
inline ColumnSchedule& column_schedule(long columns, const int* phases, int passes) {
    thread_local ColumnSchedule s;
    if (passes > ColumnSchedule::kMaxPasses)
        throw std::logic_error("column_schedule: more than 4 passes");
    if (s.columns != columns || s.passes != passes ||
        !std::equal(phases, phases + passes, s.phases)) {
        const size_t entries = size_t(passes) * size_t(columns);
        if (entries >= kMaxScheduleEntries)  // (an end may be the count itself)
            throw std::length_error("column_schedule: more than 2^28 columns in all passes");
        s.order.clear();
        s.segment_start.clear();
        for (int pass = 0; pass < passes; ++pass)
            for (long p = 0; p < phases[pass]; ++p) {
                s.segment_start.push_back(uint32_t(s.order.size()));
                for (long c = p; c < columns; c += phases[pass])
                    s.order.push_back(pass * columns + c);
            }
        s.segment_start.push_back(uint32_t(s.order.size()));
        if (s.capacity < entries) {
            s.done.reset(new std::atomic<uint64_t>[entries]);
            for (size_t e = 0; e < entries; ++e) s.done[e].store(0);
            s.capacity = entries;
            s.generation = 0;
        }
        s.columns = columns, s.passes = passes;
        std::copy(phases, phases + passes, s.phases);
    }
    ++s.generation;
    return s;
}

// The first sorted index of x-column c (0 <= c <= nx: column nx's is the set's size).
inline uint32_t column_start(const GridGeometry& g, const CellRanges& cells, long c) {
    return cells.start[uint32_t(c) * uint32_t(g.ny) * uint32_t(g.nz)];
}

// Hands out a schedule's entries one at a time, a pass's phase after the other: threads of the
// lower half of the team take each phase's columns from its left end, the others from its
// right end. A thread thus keeps to the same side of the tank in every pass and step, so the
// particles it writes stay in its own core's caches (a cache line the other core wrote costs
// far more than one of its own: docs/notes/2026-12-22-performance.md), and the two sides meet where
// their work balances. A phase is only begun once all of the phase before it has been taken,
// so an entry a column waits for is always held by a running thread or finished.
class PhaseClaims {
  public:
    explicit PhaseClaims(const ColumnSchedule& s)
        : segment_start_(s.segment_start.data()), segments_(s.segment_start.size() - 1) {
        state_.store(pack(0, segment_start_[0], segment_start_[1]), std::memory_order_relaxed);
    }

    // The next entry of order for a thread taking from the left (or right) end, or -1 when all
    // are taken.
    long next(bool from_left) {
        uint64_t v = state_.load(std::memory_order_relaxed);
        for (;;) {
            const uint64_t segment = v >> 56, lo = (v >> 28) & kMask, hi = v & kMask;
            if (lo < hi) {
                const uint64_t taken =
                    from_left ? pack(segment, lo + 1, hi) : pack(segment, lo, hi - 1);
                if (state_.compare_exchange_weak(v, taken, std::memory_order_relaxed))
                    return long(from_left ? lo : hi - 1);
            } else {
                if (segment + 1 >= segments_) return -1;
                const uint64_t opened =
                    pack(segment + 1, segment_start_[segment + 1], segment_start_[segment + 2]);
                state_.compare_exchange_weak(v, opened, std::memory_order_relaxed);
                v = state_.load(std::memory_order_relaxed);
            }
        }
    }

  private:
    static constexpr uint64_t kMask = uint64_t(kMaxScheduleEntries) - 1;
    static uint64_t pack(uint64_t segment, uint64_t lo, uint64_t hi) {
        return segment << 56 | lo << 28 | hi;
    }
    const uint32_t* segment_start_;
    uint64_t segments_;
    std::atomic<uint64_t> state_;
};

// Runs the passes' columns on all threads in one parallel region, each column once.
// The symmetric fluid pair sums visit each pair from its lower index, whose neighbours above it
// lie in its own x-column or the next, so with 2 phases the columns of one phase never write
// into each other's; a wall visiting its fluid neighbours writes into the fluid's columns
// c - 1 ... c + 1, which 3 phases keep apart. Columns of a pass less than `phases` apart may
// write into the same particles, so a column waits for those of earlier phases beside it (not
// for the whole earlier phase: seed20k's dam fills 9 columns, which whole phases would share
// out 5 and 4). A following pass's column c also waits for the pass before's columns less than
// max(phases) apart. Passes that write into different arrays run side by side: a thread done
// with one pass's last columns takes the next pass's first ones instead of waiting at a
// barrier. Every particle then receives its shares in an order fixed by the grid alone,
// whatever the number of threads and whichever thread takes a column.
template <class... Column>
void for_each_column_of_passes(const GridGeometry& g, ColumnPass<Column>... passes) {
    constexpr int kPasses = int(sizeof...(Column));
    const CellRanges* cells[] = {passes.cells...};
    const int phases[] = {passes.phases...};
    const bool follows[] = {passes.follows...};
    const long nx = long(g.nx);
    ColumnSchedule& s = column_schedule(nx, phases, kPasses);
    PhaseClaims claims(s);
#pragma omp parallel
    {
        const bool from_left = 2 * omp_get_thread_num() < omp_get_num_threads();
        for (long k = claims.next(from_left); k >= 0; k = claims.next(from_left)) {
            const long entry = s.order[size_t(k)];
            const int pass = int(entry / nx);
            const long c = entry % nx;
            const int ph = phases[pass];
            // Every column waited for belongs to an earlier phase or pass, all of whose
            // entries are taken: another thread holds it or has finished it.
            for (long b = std::max(0L, c - (ph - 1)); b <= std::min(nx - 1, c + (ph - 1)); ++b)
                if (b % ph < c % ph) s.wait_for(pass * nx + b);
            if constexpr (kPasses > 1) {
                if (pass > 0 && follows[pass]) {
                    const long reach = std::max(ph, phases[pass - 1]) - 1;
                    for (long b = std::max(0L, c - reach); b <= std::min(nx - 1, c + reach); ++b)
                        s.wait_for((pass - 1) * nx + b);
                }
            }
            const uint32_t begin = column_start(g, *cells[pass], c),
                           end = column_start(g, *cells[pass], c + 1);
            if (begin < end) {
                int i = 0;
                ((i++ == pass ? passes.column(size_t(begin), size_t(end), c) : void()), ...);
            }
            s.finish(entry);
        }
    }
}

// for_each_column_of_passes over the `leading` passes and the walls' and bodies' passes, each
// where it is on; boundary(on_bodies, follows) makes either. The bodies' pass follows the
// walls', so that every fluid particle gets their shares in an order fixed by the grid.
template <class Boundary, class... Leading>
void for_each_column_with_boundary(const GridGeometry& g, bool walls, bool bodies,
                                   Boundary&& boundary, ColumnPass<Leading>... leading) {
    if (walls && bodies)
        for_each_column_of_passes(g, leading..., boundary(false, false), boundary(true, true));
    else if (walls)
        for_each_column_of_passes(g, leading..., boundary(false, false));
    else if (bodies)
        for_each_column_of_passes(g, leading..., boundary(true, false));
    else if constexpr (sizeof...(Leading) > 0)
        for_each_column_of_passes(g, leading...);
}

// The index range [lo, hi) of a cell-sorted set's arrays that only one column's thread writes
// while that column of for_each_column_of_passes runs: the set's x-columns [first, last)
// (clamped to the grid) that the column writes into, which no column running beside it writes
// into (a pair column c writes into c and c + 1, a boundary column into c - 1 ... c + 1). A
// vector whose lanes all lie in it may be read and stored back whole (add_to_lanes). Empty
// when those columns hold no particles.
struct OwnedRange {
    size_t lo = 0, hi = 0;  // empty: no vector lies in it
    bool empty() const { return lo >= hi; }
    // (A vector that starts in the arrays' front padding, first < 0, lies in no range.)
    bool holds(ptrdiff_t first, size_t lanes) const {
        return first >= ptrdiff_t(lo) && size_t(first) + lanes <= hi;
    }
};

inline OwnedRange owned_columns(const GridGeometry& g, const CellRanges& cells, long first,
                                long last) {
    first = std::max(0L, first), last = std::min(long(g.nx), last);
    if (first >= last) return {};
    return {column_start(g, cells, first), column_start(g, cells, last)};
}

}  // namespace buoy
