#pragma once
// Which implementation runs the neighbour sums: the plain scalar loops of wcsph_stages.cpp
// (the reference) or the Highway SIMD loops (density_sums_simd.cpp, force_sums_simd.cpp,
// dfsph_sums_simd.cpp), on the best target the CPU supports (chosen at run time) or on one
// named target, for comparisons and tests.
#include <cstdint>
#include <string>
#include <vector>

namespace buoy {

enum class SimdMode { Scalar, Auto };

// Process-wide, like the thread count. The default is Auto, or what the environment
// variable BUOY_SIMD says when it is set: "scalar", "auto" or a target's name (restricting
// the SIMD path to it), in the tests as in the command.
SimdMode simd_mode();
void set_simd_mode(SimdMode mode);

// The SIMD targets this binary holds and this CPU runs, best first, as Highway's bits.
std::vector<int64_t> simd_targets();
// Highway's name of a target, lower case ("avx3", "avx2", "sse4", "emu128", ...).
std::string simd_target_name(int64_t target);
// Runs the SIMD path on this one target only (one of simd_targets()); 0 lifts the restriction.
void restrict_simd_target(int64_t target);
// What runs now: "scalar", or the name of the target the SIMD path dispatches to.
std::string active_simd_name();

// Applies a --simd / BUOY_SIMD value: "scalar", "auto", or a target name from simd_targets().
// Returns false (and changes nothing) when the value names none of them.
bool select_simd(const std::string& value);
// The values select_simd accepts here, for messages: "scalar, auto, avx3, avx2, ...".
std::string simd_choices();

}  // namespace buoy
