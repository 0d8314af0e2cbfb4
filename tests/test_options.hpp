#pragma once
// How the tests run their worlds: on the SIMD path BUOY_SIMD names ("scalar", "auto" or a
// target; the best when unset), so that `BUOY_SIMD=avx2 build/tests/buoy_validation_tests`
// checks the physics on that path. The library itself reads no environment variable: the
// tests pass the choice on, as the command does with --simd.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/simulation.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy::testing {

inline SimdChoice test_simd() {
    static const SimdChoice choice = [] {
        const char* env = std::getenv("BUOY_SIMD");
        if (!env) return SimdChoice::best();
        const std::optional<SimdChoice> parsed = parse_simd_choice(env);
        if (!parsed) {
            std::fprintf(stderr, "BUOY_SIMD: '%s' is not one of: %s\n", env,
                         simd_choices().c_str());
            std::exit(2);
        }
        return *parsed;
    }();
    return choice;
}

inline ExecutionOptions test_options() {
    ExecutionOptions options;
    options.simd = test_simd();
    return options;
}

}  // namespace buoy::testing
