#pragma once
// The scene loader (its public half, parse_scene and load_scene, is declared in
// buoy/scene.hpp).
#include <string>

#include "buoy/scene.hpp"

namespace buoy {

// The scene file's text (load_scene's first half); throws SceneError naming the path.
std::string read_scene_file(const std::string& path);

}  // namespace buoy
