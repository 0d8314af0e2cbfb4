#pragma once
#include <string>

#include "scene/world_def.hpp"

namespace buoy {

// Parses and validates a scene (docs/scene-format.md). Throws SceneError with a one-line
// message naming `file`, the key path and the value.
WorldDef parse_scene(const std::string& text, const std::string& file);
WorldDef load_scene(const std::string& path);
// The scene file's text (load_scene's first half); throws SceneError naming the path.
std::string read_scene_file(const std::string& path);

}  // namespace buoy
