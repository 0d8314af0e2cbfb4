#pragma once
// Resizing a particle array that outgrows its capacity: an eighth more room instead of the
// doubling std::vector gives, so that a set near its working size (a split world's part, whose
// share drifts from step to step) holds little slack.
#include <cstddef>

namespace buoy {

template <class Vector>
void resize_with_headroom(Vector& v, size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 8);
    v.resize(n);
}

}  // namespace buoy
