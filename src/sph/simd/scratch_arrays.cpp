#include "sph/simd/scratch_arrays.hpp"

#include <algorithm>
#include <stdexcept>

#include "sph/simd/particle_blocks.hpp"

namespace buoy {

void fill_zero(std::initializer_list<float*> arrays, size_t n) {
    std::array<float*, 12> a{};
    if (arrays.size() > a.size()) throw std::logic_error("fill_zero: more than 12 arrays");
    size_t count = 0;
    for (float* p : arrays)
        if (p) a[count++] = p;
#pragma omp parallel for schedule(static)
    for (long b = 0; b < long((n + kSimdBlock - 1) / kSimdBlock); ++b) {
        const size_t begin = size_t(b) * kSimdBlock, end = std::min(n, begin + kSimdBlock);
        for (size_t k = 0; k < count; ++k) std::fill(a[k] + begin, a[k] + end, 0.0f);
    }
}

}  // namespace buoy
