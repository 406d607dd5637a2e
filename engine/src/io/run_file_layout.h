// Where everything lives in a run or packing file (H5MD 1.1 plus a /jammap group):
// the one list of paths that the writer (run_file.cpp) and the reader
// (run_file_reader.cpp) share, so that they cannot disagree.
//
// Layout (T = snapshots, R = series rows, N grains, Nb/Nt plate particles, M contacts):
//   /h5md                      version = [1, 1]; author{name}; creator{name, version}
//   /jammap                    kind = "packing" | "run"; summary (JSON). The wall clock is
//                              beside the file, RUN.timing.json (older files: timing{profile})
// Every dataset has an H5MD `unit` attribute: D, m, tau and their products as in
// docs/scene.md ("m/(D tau^2)"), "1" for pure numbers, counts and indices.
//   /parameters                scene (JSON text), seed, version, git_sha; scene_json dataset
//   /particles/grains          box{dimension, boundary, edges[3]}; id, mass, diameter [N]
//       position, image, velocity, angular_velocity      {step, time, value [T, N, 3]}
//   /particles/bottom_plate    box (hard link), position [Nb, 3], mass, id
//   /particles/top_plate       box (hard link), position [Nt, 3] (reference), mass, id,
//                              top_mass; motion_image, motion_fraction, motion_velocity
//                              {step, time, value [T, 2]}
//   /particles/fixed_grains    box (hard link), position [Nf, 3], mass, id (after the top plate's);
//                              only when the scene has fixed grains
//   /connectivity/contacts     {step, time, value int64 [T, M, 2], padded with -1}
//   /observables/<series field>              {step, time, value [R, ...]}
//   /observables/contacts/normal_force, tangential_force {..., value [T, M, 3], NaN padding}
//   /observables/contacts/count              {..., value int64 [T]}
//
// Everything sampled together shares one pair of step/time datasets through hard
// links (H5MD allows this): series elements share those stored in
// /observables/kinetic_energy, snapshot elements those in /particles/grains/position.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "observables.h"

namespace jammap::layout {

inline constexpr const char* h5md = "/h5md";
inline constexpr const char* jammap = "/jammap";  // attributes kind, summary
inline constexpr const char* timing = "/jammap/timing";
inline constexpr const char* parameters = "/parameters";  // attributes scene, seed, version, git_sha
inline constexpr const char* scene_dataset = "/parameters/scene_json";

inline constexpr const char* grains = "/particles/grains";
inline constexpr const char* bottom_plate = "/particles/bottom_plate";
inline constexpr const char* top_plate = "/particles/top_plate";
inline constexpr const char* fixed_grains = "/particles/fixed_grains";
inline constexpr const char* contacts = "/connectivity/contacts";
inline constexpr const char* contact_normal_force = "/observables/contacts/normal_force";
inline constexpr const char* contact_tangential_force = "/observables/contacts/tangential_force";
inline constexpr const char* contact_count = "/observables/contacts/count";

// `/particles/grains/position` from (grains, "position").
inline std::string path(const char* group, const char* name) { return std::string(group) + "/" + name; }

// The series: one H5MD element /observables/<name> per field of SeriesRow.
inline constexpr const char* observables = "/observables";
inline constexpr const char* series_clock = "/observables/kinetic_energy";  // holds the series' step and time

struct SeriesField {
  const char* name;
  std::vector<std::size_t> shape;  // of one row's value
  const double* (*values)(const SeriesRow&);
  const char* unit;  // H5MD unit attribute, reduced units of docs/scene.md
};

inline std::string series_element(const SeriesField& field) { return path(observables, field.name); }

// The series fields in file order. To record a new observable: a field of SeriesRow
// (core/observables.h), computed in series_row(), and a line here.
inline const std::vector<SeriesField>& series_fields() {
  static const std::vector<SeriesField> fields{
      {"plate_position", {2}, [](const SeriesRow& r) { return r.plate_position.data(); }, "D"},
      {"plate_velocity", {2}, [](const SeriesRow& r) { return r.plate_velocity.data(); }, "D/tau"},
      {"applied_stress", {2}, [](const SeriesRow& r) { return r.applied_stress.data(); }, "m/(D tau^2)"},
      {"top_wall_stress", {2}, [](const SeriesRow& r) { return r.top_wall_stress.data(); }, "m/(D tau^2)"},
      {"bottom_wall_stress", {2}, [](const SeriesRow& r) { return r.bottom_wall_stress.data(); }, "m/(D tau^2)"},
      {"kinetic_energy", {}, [](const SeriesRow& r) { return &r.kinetic_energy; }, "m D^2/tau^2"},
      {"elastic_energy", {}, [](const SeriesRow& r) { return &r.elastic_energy; }, "m D^2/tau^2"},
      {"mean_contact_number", {}, [](const SeriesRow& r) { return &r.mean_contact_number; }, "1"},
      {"stress", {3, 3}, [](const SeriesRow& r) { return r.stress.data(); }, "m/(D tau^2)"},
  };
  return fields;
}

}  // namespace jammap::layout
