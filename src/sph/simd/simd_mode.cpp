#include "sph/simd/simd_mode.hpp"

#include <cctype>
#include <cstdlib>
#include <optional>

#include <hwy/highway.h>
#include <hwy/targets.h>

#include "sph/simd/neighbour_sums_simd.hpp"

namespace buoy {
namespace {

// A --simd / BUOY_SIMD value: restricts the SIMD path as it says and returns the mode, or
// nothing (and changes nothing) when it names no choice.
std::optional<SimdMode> apply_simd_value(const std::string& value) {
    if (value == "scalar") return SimdMode::Scalar;
    if (value == "auto") {
        restrict_simd_target(0);
        return SimdMode::Auto;
    }
    for (int64_t t : simd_targets())
        if (simd_target_name(t) == value) {
            restrict_simd_target(t);
            return SimdMode::Auto;
        }
    return std::nullopt;
}

// BUOY_SIMD, for every program that links the library (the tests too). A value that names
// no choice is left to the command to report (main.cpp).
SimdMode initial_mode() {
    const char* env = std::getenv("BUOY_SIMD");
    return env ? apply_simd_value(env).value_or(SimdMode::Auto) : SimdMode::Auto;
}

SimdMode& current_mode() {
    static SimdMode mode = initial_mode();
    return mode;
}

}  // namespace

SimdMode simd_mode() {
    return current_mode();
}
void set_simd_mode(SimdMode mode) {
    current_mode() = mode;
}

// The target the SIMD path is restricted to (0: none).
int64_t& restricted_target() {
    static int64_t target = 0;
    return target;
}

std::vector<int64_t> simd_targets() {
    // Highway lists the lowest bit first, and on x86 lower bits are the better targets. The
    // list is taken without the restriction, which Highway's list would reflect.
    hwy::SetSupportedTargetsForTest(0);
    std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
    hwy::SetSupportedTargetsForTest(restricted_target());
    return targets;
}

std::string simd_target_name(int64_t target) {
    // Highway's own one-lane fallback, not to be confused with our scalar reference.
    if (target == HWY_SCALAR) return "hwy_scalar";
    std::string name = hwy::TargetName(target);
    for (char& ch : name) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return name;
}

void restrict_simd_target(int64_t target) {
    restricted_target() = target;
    hwy::SetSupportedTargetsForTest(target);
}

std::string active_simd_name() {
    if (simd_mode() == SimdMode::Scalar) return "scalar";
    return simd_target_name(simd_dispatched_target());
}

bool select_simd(const std::string& value) {
    const std::optional<SimdMode> mode = apply_simd_value(value);
    if (mode) set_simd_mode(*mode);
    return mode.has_value();
}

std::string simd_choices() {
    std::string s = "scalar, auto";
    for (int64_t t : simd_targets()) s += ", " + simd_target_name(t);
    return s;
}

}  // namespace buoy
