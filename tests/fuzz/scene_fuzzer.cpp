// libFuzzer entry point over scene files (docs/testing.md, "Fuzzing the scene loader"):
// clang only, configured with -DBUOY_FUZZ=ON.
#include <cstddef>
#include <cstdint>
#include <string>

#include "exercise_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    buoy::fuzz::exercise_scene(text, "fuzz.json");
    return 0;
}
