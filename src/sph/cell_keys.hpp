#pragma once
// The grid cell of each particle, as the sort needs it: its key and, over a range of
// particles, the smallest and largest key and how many lie inside the domain.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "sph/grid.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

// The key of a particle outside the domain.
constexpr uint32_t kOutsideKey = std::numeric_limits<uint32_t>::max();

// The smallest and largest key among some particles and how many lie inside the domain.
struct KeySpan {
    uint32_t lo = kOutsideKey, hi = 0;
    uint32_t kept = 0;
};

// keys[i] for the particles [begin, end): GridGeometry::key_of, or kOutsideKey for those
// outside the domain (NaN included); and their span. In the vectors of the target `simd`
// names (Highway); the keys are whole numbers, the same on every target.
KeySpan assign_cell_keys(const GridGeometry& grid, const float* x, const float* y, const float* z,
                         size_t begin, size_t end, uint32_t* keys, const SimdChoice& simd);

}  // namespace buoy
