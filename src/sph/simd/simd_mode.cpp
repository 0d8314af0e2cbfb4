#include "sph/simd/simd_mode.hpp"

#include <cctype>

#include <hwy/highway.h>
#include <hwy/targets.h>

namespace buoy {
namespace {

// Highway's own rule for a set of targets' entry in the dispatch tables
// (hwy::ChosenTarget::GetIndex), on a ChosenTarget of our own: the process-wide one that
// HWY_DYNAMIC_DISPATCH reads is never touched. This file is compiled with the same
// HWY_DISABLED_TARGETS as the SIMD files, so the tables' layout is the same.
size_t dispatch_index_of(int64_t targets) {
    hwy::ChosenTarget chosen;
    chosen.Update(targets);
    return chosen.GetIndex();
}

}  // namespace

std::string SimdChoice::name() const {
    return scalar ? "scalar" : simd_target_name(target);
}

SimdChoice SimdChoice::best() {
    return on_target(simd_targets().front());
}

SimdChoice SimdChoice::scalar_loops() {
    SimdChoice choice = best();
    choice.scalar = true;
    return choice;
}

SimdChoice SimdChoice::on_target(int64_t target) {
    SimdChoice choice;
    choice.target = target;
    choice.dispatch_index = dispatch_index_of(target);
    return choice;
}

std::vector<int64_t> simd_targets() {
    // Highway lists the lowest bit first, and on x86 lower bits are the better targets.
    return hwy::SupportedAndGeneratedTargets();
}

std::string simd_target_name(int64_t target) {
    // Highway's own one-lane fallback, not to be confused with our scalar reference.
    if (target == HWY_SCALAR) return "hwy_scalar";
    std::string name = hwy::TargetName(target);
    for (char& ch : name) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return name;
}

std::optional<SimdChoice> parse_simd_choice(const std::string& value) {
    if (value == "scalar") return SimdChoice::scalar_loops();
    if (value == "auto") return SimdChoice::best();
    for (int64_t t : simd_targets())
        if (simd_target_name(t) == value) return SimdChoice::on_target(t);
    return std::nullopt;
}

std::string simd_choices() {
    std::string s = "scalar, auto";
    for (int64_t t : simd_targets()) s += ", " + simd_target_name(t);
    return s;
}

}  // namespace buoy
