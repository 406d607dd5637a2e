// `jamana repro`: do two run files hold the same physics? Every dataset (values
// bitwise, shape, datatype), every attribute and the link structure must agree,
// except under the excluded groups (by default /jammap/timing, the wall clock).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

struct ContentDifference {
  std::string path;                  // object path, e.g. /particles/grains/position/value
  std::string attribute;             // attribute name, empty for the object itself
  std::string kind;                  // "value", "shape", "dtype", "missing", "object_type", "link"
  std::vector<std::uint64_t> index;  // element index for "value" differences, else empty
  nlohmann::json a, b;               // what each file holds there
};

struct ReproResult {
  std::optional<ContentDifference> first_difference;  // none: identical
  bool identical() const { return !first_difference; }
};

// Objects are visited in a fixed order (attributes first, then members by name),
// so "first" is reproducible. Throws InputError if either file is unusable.
ReproResult compare_physics_content(const std::string& path_a, const std::string& path_b,
                                    const std::vector<std::string>& excluded = {"/jammap/timing"});

nlohmann::json to_json(const ReproResult& result);

}  // namespace jammap::analysis
