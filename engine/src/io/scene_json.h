// Scene <-> JSON, with validation at the boundary.
//
// Every error names the field's JSON path and what was expected, in one line:
//   protocol.sigma: expected a number > 0, got -1
// Unknown keys, wrong types and out-of-range values are all errors.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "scene.h"

namespace jammap {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parse and validate. A "fidelity" preset fills its fields first; explicit values win.
Scene scene_from_json(const nlohmann::json& j);
// Read a file (SceneError on a missing file or invalid JSON syntax, naming the file).
Scene load_scene(const std::string& path);
// The effective scene after defaults and presets; scene_from_json(scene_to_json(s)) == s.
nlohmann::json scene_to_json(const Scene& s);

}  // namespace jammap
