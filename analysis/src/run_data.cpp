// Readers for the parts of the run-file layout (engine/src/run_file.cpp) that the
// analysis uses. Shapes are checked against the layout so that a file from
// another tool fails with a message rather than a wrong answer.
#include "run_data.h"

#include <cstring>

#include "hdf5_handle.h"

namespace jammap::analysis {
namespace {

using Dims = std::vector<hsize_t>;

std::string shape_text(const Dims& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + "]";
}

class RunFileReader {
 public:
  explicit RunFileReader(std::string path) : path_(std::move(path)), file_(open_hdf5_file(path_)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ": " + what + " (expected a jamsim run file)");
  }

  bool has(const std::string& name) const {
    for (std::size_t slash = name.find('/', 1);; slash = name.find('/', slash + 1)) {
      const std::string prefix = name.substr(0, slash);
      if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      if (slash == std::string::npos) return true;
    }
  }

  H5Handle dataset(const std::string& name) const {
    if (!has(name)) fail("missing dataset " + name);
    H5Handle d(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid()) fail("cannot open dataset " + name);
    return d;
  }

  Dims shape(hid_t dataset, const std::string& name) const {
    const H5Handle space(H5Dget_space(dataset), H5Sclose);
    const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0) fail("cannot read the shape of " + name);
    Dims dims(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return dims;
  }

  // A dataset whose trailing dimensions must equal `trailing` (0 = any); optionally
  // only row `row` of its leading axis. Returns values and the full shape.
  template <typename T>
  std::vector<T> read(const std::string& name, const Dims& trailing, Dims* full_shape = nullptr,
                      std::optional<hsize_t> row = std::nullopt) const {
    const H5Handle d = dataset(name);
    const Dims dims = shape(d.get(), name);
    bool ok = dims.size() == trailing.size() + 1;
    for (std::size_t i = 0; ok && i < trailing.size(); ++i) ok = trailing[i] == 0 || dims[i + 1] == trailing[i];
    if (!ok) {
      Dims expected{0};
      expected.insert(expected.end(), trailing.begin(), trailing.end());
      fail(name + " has shape " + shape_text(dims) + ", expected rank " + std::to_string(expected.size()) +
           " with trailing " + shape_text(trailing));
    }
    if (full_shape) *full_shape = dims;
    Dims start(dims.size(), 0), count = dims;
    if (row) {
      if (*row >= dims[0]) fail(name + " has no row " + std::to_string(*row));
      start[0] = *row;
      count[0] = 1;
    }
    hsize_t n = 1;
    for (const hsize_t c : count) n *= c;
    std::vector<T> values(n);
    if (n == 0) return values;
    const H5Handle file_space(H5Dget_space(d.get()), H5Sclose);
    const H5Handle memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    hid_t memory_type = H5T_NATIVE_DOUBLE;
    if constexpr (std::is_same_v<T, std::int64_t>) memory_type = H5T_NATIVE_INT64;
    if constexpr (std::is_same_v<T, std::int32_t>) memory_type = H5T_NATIVE_INT32;
    if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dread(d.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()) < 0) {
      fail("cannot read dataset " + name + ": truncated or corrupt file");
    }
    return values;
  }

  std::string string_attribute(const std::string& object, const char* name) const {
    if (!has(object) && object != "/") fail("missing group " + object);
    const std::string where = object + " attribute " + name;
    if (H5Aexists_by_name(file_.get(), object.c_str(), name, H5P_DEFAULT) <= 0) fail("missing " + where);
    const H5Handle attribute(H5Aopen_by_name(file_.get(), object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const H5Handle type(attribute.valid() ? H5Aget_type(attribute.get()) : -1, H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) fail(where + " is not a string");
    if (H5Tis_variable_str(type.get()) > 0) {
      char* text = nullptr;
      if (H5Aread(attribute.get(), type.get(), &text) < 0) fail("cannot read " + where);
      std::string result = text ? text : "";
      H5free_memory(text);
      return result;
    }
    std::string buffer(H5Tget_size(type.get()), '\0');
    if (H5Aread(attribute.get(), type.get(), buffer.data()) < 0) fail("cannot read " + where);
    buffer.resize(std::strlen(buffer.c_str()));
    return buffer;
  }

  nlohmann::json json_attribute(const std::string& object, const char* name) const {
    const std::string text = string_attribute(object, name);
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      fail(object + " attribute " + name + " is not valid JSON");
    }
  }

  bool has_attribute(const std::string& object, const char* name) const {
    return has(object) && H5Aexists_by_name(file_.get(), object.c_str(), name, H5P_DEFAULT) > 0;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  H5Handle file_;
};

std::vector<std::array<double, 2>> pairs(const std::vector<double>& flat) {
  std::vector<std::array<double, 2>> out(flat.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

std::vector<Triple> triples(const std::vector<double>& flat) {
  std::vector<Triple> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

template <typename T>
T scene_value(const RunFileReader& in, const nlohmann::json& scene, const char* section, const char* key) {
  try {
    return scene.at(section).at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    in.fail(std::string("/parameters scene has no usable ") + section + "." + key);
  }
}

}  // namespace

RunParameters read_run_parameters(const std::string& path) {
  const RunFileReader in(path);
  const nlohmann::json scene = in.json_attribute("/parameters", "scene");
  RunParameters p;
  p.sigma = scene_value<double>(in, scene, "protocol", "sigma");
  p.protocol = scene_value<std::string>(in, scene, "protocol", "type");
  p.mu = scene_value<double>(in, scene, "contact", "mu");
  p.phi = scene_value<double>(in, scene, "system", "phi");
  p.seed = scene_value<std::uint64_t>(in, scene, "system", "seed");
  p.box = scene_value<std::array<double, 3>>(in, scene, "system", "box");
  // The achieved φ is a property of the packing, reported by the preparation.
  if (in.has_attribute("/jammap", "summary")) {
    const nlohmann::json summary = in.json_attribute("/jammap", "summary");
    const nlohmann::json preparation = summary.value("preparation", nlohmann::json::object());
    if (preparation.contains("phi") && preparation["phi"].is_number()) {
      p.phi_achieved = preparation["phi"].get<double>();
    } else if (summary.contains("phi") && summary["phi"].is_number()) {
      p.phi_achieved = summary["phi"].get<double>();
    }
  }
  return p;
}

nlohmann::json read_scene(const std::string& path) {
  const RunFileReader in(path);
  return in.json_attribute("/parameters", "scene");
}

PlateSeries read_plate_series(const std::string& path) {
  const RunFileReader in(path);
  PlateSeries s;
  Dims shape;
  s.displacement = pairs(in.read<double>("/observables/plate_position/value", {2}, &shape));
  s.time = in.read<double>("/observables/plate_position/time", {});
  s.applied_stress = pairs(in.read<double>("/observables/applied_stress/value", {2}));
  if (s.time.size() != s.displacement.size() || s.applied_stress.size() != s.displacement.size()) {
    in.fail("/observables: plate_position, its time and applied_stress have different lengths");
  }
  if (s.time.empty()) in.fail("/observables/plate_position is empty (no series rows)");
  return s;
}

ContactNetwork read_contact_network(const std::string& path, long index) {
  const RunFileReader in(path);
  ContactNetwork net;
  Dims shape;
  in.read<double>("/particles/grains/position/time", {}, &shape);
  net.snapshots = shape.at(0);
  if (net.snapshots == 0) in.fail("no snapshot in /particles/grains/position");
  const long count = static_cast<long>(net.snapshots);
  const long k = index < 0 ? count + index : index;
  if (k < 0 || k >= count) {
    in.fail("no snapshot " + std::to_string(index) + " (the file has " + std::to_string(count) + ")");
  }
  net.snapshot = static_cast<std::size_t>(k);
  const auto row = static_cast<hsize_t>(k);
  StateRecord& s = net.state;
  s.position = triples(in.read<double>("/particles/grains/position/value", {0, 3}, nullptr, row));
  s.time = in.read<double>("/particles/grains/position/time", {}, nullptr, row).at(0);
  const auto edges = in.read<double>("/particles/grains/box/edges", {});
  if (edges.size() != 3) in.fail("/particles/grains/box/edges must hold 3 values");
  s.box = {edges[0], edges[1], edges[2]};
  if (in.has("/particles/bottom_plate/position")) {
    s.bottom_plate = triples(in.read<double>("/particles/bottom_plate/position", {3}));
  }
  if (in.has("/particles/top_plate/position")) {
    s.top_plate_reference = triples(in.read<double>("/particles/top_plate/position", {3}));
    const auto image = in.read<std::int64_t>("/particles/top_plate/motion_image/value", {2}, nullptr, row);
    const auto frac = in.read<double>("/particles/top_plate/motion_fraction/value", {2}, nullptr, row);
    s.top.image = {image[0], image[1]};
    s.top.frac = {frac[0], frac[1]};
  }
  Dims contact_shape;
  const auto ids = in.read<std::int64_t>("/connectivity/contacts/value", {0, 2}, &contact_shape, row);
  const auto normal = in.read<double>("/observables/contacts/normal_force/value", {0, 3}, nullptr, row);
  const auto tangential = in.read<double>("/observables/contacts/tangential_force/value", {0, 3}, nullptr, row);
  const auto listed = in.read<std::int64_t>("/observables/contacts/count/value", {}, nullptr, row).at(0);
  const std::size_t width = contact_shape.at(1);
  if (listed < 0 || static_cast<std::size_t>(listed) > width || normal.size() != 3 * width ||
      tangential.size() != 3 * width) {
    in.fail("contact count and contact arrays disagree at snapshot " + std::to_string(k));
  }
  const auto particles =
      static_cast<std::int64_t>(s.position.size() + s.bottom_plate.size() + s.top_plate_reference.size());
  for (std::size_t c = 0; c < static_cast<std::size_t>(listed); ++c) {
    ContactRecord r;
    r.pair = {ids[2 * c], ids[2 * c + 1]};
    if (r.pair[0] < 0 || r.pair[1] < 0 || r.pair[0] >= particles || r.pair[1] >= particles) {
      in.fail("contact " + std::to_string(c) + " at snapshot " + std::to_string(k) + " names no particle");
    }
    r.normal_force = {normal[3 * c], normal[3 * c + 1], normal[3 * c + 2]};
    r.tangential_force = {tangential[3 * c], tangential[3 * c + 1], tangential[3 * c + 2]};
    net.contacts.push_back(r);
  }
  return net;
}

}  // namespace jammap::analysis
