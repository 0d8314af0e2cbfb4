#pragma once
// Which implementation runs a world's neighbour sums: the plain scalar loops of
// wcsph_stages.cpp and dfsph_stages.cpp (the reference) or the Highway SIMD loops
// (density_sums_simd.cpp, force_sums_simd.cpp, dfsph_sums_simd.cpp), on the best target this
// CPU runs or on one named target, for comparisons and tests. Each world holds its own choice
// (FluidParams::simd) and the SIMD files dispatch through it (simd_dispatch.hpp): nothing
// here is process-wide, so two worlds in one process may run on different targets.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace buoy {

struct SimdChoice {
    // The scalar reference loops. The cell keys (grid.cpp) still run on `target`: they are
    // integers, the same on every target (tests/grid_test.cpp).
    bool scalar = false;
    int64_t target = 0;         // Highway's bit of the SIMD path's target
    size_t dispatch_index = 0;  // that target's entry in Highway's dispatch tables

    // "scalar", or the target's name ("avx3", "avx2", "sse4", "emu128", ...).
    std::string name() const;

    // The best target this binary holds and this CPU runs.
    static SimdChoice best();
    // The scalar reference loops.
    static SimdChoice scalar_loops();
    // The SIMD path on `target` alone (one of simd_targets()).
    static SimdChoice on_target(int64_t target);

    bool operator==(const SimdChoice&) const = default;
};

// The SIMD targets this binary holds and this CPU runs, best first, as Highway's bits.
std::vector<int64_t> simd_targets();
// Highway's name of a target, lower case ("avx3", "avx2", "sse4", "emu128", ...).
std::string simd_target_name(int64_t target);

// A --simd value (or BUOY_SIMD, read by the command and the tests, never by the library):
// "scalar", "auto" (the best) or a target's name from simd_targets(); nothing when it names
// none of them.
std::optional<SimdChoice> parse_simd_choice(const std::string& value);
// The values parse_simd_choice accepts here, for messages: "scalar, auto, avx3, avx2, ...".
std::string simd_choices();

}  // namespace buoy
