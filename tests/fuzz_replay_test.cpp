// The inputs the fuzzers (tests/fuzz/) once crashed on, run again in every build, the
// sanitizer build included: each must now end in a scene error or a clean run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz/exercise_scene.hpp"

namespace buoy {
namespace {

TEST(Fuzz, InputsThatOnceCrashedAreRefusedOrRunCleanly) {
    const std::filesystem::path folder =
        std::filesystem::path(BUOY_SOURCE_DIR) / "tests/fuzz/regressions";
    int inputs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        std::ifstream file(entry.path(), std::ios::binary);
        std::stringstream text;
        text << file.rdbuf();
        // Every one of them was bad input: the loader or the world refuses it.
        const int reached = fuzz::exercise_scene(text.str(), entry.path().string());
        EXPECT_TRUE(reached == 0 || reached == 2) << entry.path() << ": reached " << reached;
        ++inputs;
    }
    EXPECT_GE(inputs, 3);
}

}  // namespace
}  // namespace buoy
