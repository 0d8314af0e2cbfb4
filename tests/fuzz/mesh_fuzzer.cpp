// libFuzzer entry point over OBJ files, the other input a scene reads: the bytes after the
// first four (which choose the mesh's scale and the coupling) are written out as an OBJ file,
// and a small tank with a body of that mesh is built and stepped. Clang only, configured
// with -DBUOY_FUZZ=ON; see README.md, "Fuzzing".
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "exercise_scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    const double scale = std::pow(10.0, -3.0 + 3.0 * in.ConsumeProbability<double>());
    const bool impulse = in.ConsumeBool();
    const bool dfsph = in.ConsumeBool();
    const std::string obj = in.ConsumeRemainingBytesAsString();
    const std::string path = "/tmp/buoy_mesh_fuzz_" + std::to_string(getpid()) + ".obj";
    std::ofstream(path, std::ios::binary) << obj;
    char scene[1024];
    std::snprintf(scene, sizeof scene,
                  R"({"duration": 0.01,
  "solver": {"method": "%s", "particle_spacing": 0.05},
  "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
  "fluid": [{"box": {"min": [0, 0, 0], "max": [1, 0.4, 1]}}],
  "bodies": [{"name": "hull", "shape": "mesh", "mesh": "%s", "scale": %.17g,
              "density": 500, "position": [0.5, 0.5, 0.5]}],
  "coupling": {"method": "%s"}})",
                  dfsph ? "dfsph" : "wcsph", path.c_str(), scale, impulse ? "impulse" : "pressure");
    if (std::getenv("BUOY_FUZZ_PRINT")) std::fprintf(stderr, "%s\n", scene);
    buoy::fuzz::exercise_scene(scene, "fuzz.json", 1e5, 3);
    std::remove(path.c_str());
    return 0;
}
