#pragma once
// Per-particle arrays whose memory begins a SIMD vector before their first element. A split
// run's process holds its first cell later (or earlier) in its arrays than one process does,
// and the SIMD sums lay out a neighbour run there as one process does
// (sph/simd/simd_kernels-inl.h, last_vector_start): its vector may then start before the
// process's arrays, and the lanes' sums round as one process's (docs/parallel.md).
#include <algorithm>
#include <cstddef>
#include <new>
#include <vector>

namespace buoy {

// The bytes before the first element: the widest vector (AVX-512, 16 floats). They are read
// only in lanes that a mask drops, and written back unchanged; they hold ones, so that what a
// pass works out in those lanes before dropping them stays finite (a density of 0 there
// would make a volume infinite, and 0 times it a NaN in a sum).
inline constexpr size_t kFrontPadBytes = 64;

template <class T>
struct FrontPaddedAllocator {
    using value_type = T;
    FrontPaddedAllocator() = default;
    template <class U>
    FrontPaddedAllocator(const FrontPaddedAllocator<U>&) {}

    static_assert(kFrontPadBytes % sizeof(T) == 0);
    T* allocate(size_t n) {
        auto* block = static_cast<unsigned char*>(
            ::operator new(kFrontPadBytes + n * sizeof(T), std::align_val_t(kFrontPadBytes)));
        T* first = reinterpret_cast<T*>(block + kFrontPadBytes);
        std::fill(first - kFrontPadBytes / sizeof(T), first, T(1));
        return first;
    }
    void deallocate(T* p, size_t) {
        ::operator delete(reinterpret_cast<unsigned char*>(p) - kFrontPadBytes,
                          std::align_val_t(kFrontPadBytes));
    }
    template <class U>
    bool operator==(const FrontPaddedAllocator<U>&) const {
        return true;
    }
};

// The fluid's per-particle floats, and every array of the fluid's length that the SIMD
// neighbour sums read by a neighbour's index.
using ParticleFloats = std::vector<float, FrontPaddedAllocator<float>>;

}  // namespace buoy
