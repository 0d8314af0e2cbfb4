#pragma once
// Per-particle float arrays that the SIMD neighbour sums work in: lent by the caller where it
// has them (NeighbourSets::scratch), so the step allocates nothing once warm.
#include <array>
#include <cstddef>
#include <initializer_list>
#include <vector>

#include "base/padded_vector.hpp"
#include "sph/wcsph_stages.hpp"

namespace buoy {

// `count` float arrays of n elements: the sets' lent scratch where it is large enough, else
// the object's own.
class Scratch {
  public:
    Scratch(const NeighbourSets& sets, size_t n, int count) {
        for (int a = 0; a < count; ++a) {
            if (sets.scratch[size_t(a)] && sets.scratch_size >= n) {
                arrays_[size_t(a)] = sets.scratch[size_t(a)];
            } else {
                own_[size_t(a)].resize(n);
                arrays_[size_t(a)] = own_[size_t(a)].data();
            }
        }
    }
    float* operator[](int a) const { return arrays_[size_t(a)]; }

  private:
    std::array<float*, 7> arrays_{};
    std::array<ParticleFloats, 7> own_;
};

// a[i] = 0 for i < n in each of the arrays given (null ones skipped, at most 12), in one
// OpenMP region.
void fill_zero(std::initializer_list<float*> arrays, size_t n);

}  // namespace buoy
