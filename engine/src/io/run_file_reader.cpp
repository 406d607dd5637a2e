// The run-file reader on the HDF5 C API. Every read runs through Impl::guard: a
// failure (h5::Failure, described without the file name) becomes one InputError line
// "<file>: <what> (expected a jamsim run file)".
//
// The HDF5 library used here is serial: readers must not be used from several
// threads at once.
#include "run_file_reader.h"

#include <cmath>

#include "scene_json.h"

#include <algorithm>
#include <optional>

#include "hdf5_io.h"
#include "run_file_layout.h"

namespace jammap {

using namespace h5;

namespace {

std::string grains(const char* name) { return layout::path(layout::grains, name); }
std::string top(const char* name) { return layout::path(layout::top_plate, name); }
std::string value_of(const char* element) { return layout::path(element, "value"); }

std::vector<std::array<double, 2>> to_pairs(const std::vector<double>& flat) {
  std::vector<std::array<double, 2>> out(flat.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

std::vector<Triple> to_triples(const std::vector<double>& flat) {
  std::vector<Triple> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

std::vector<std::array<std::int32_t, 3>> to_int_triples(const std::vector<std::int32_t>& flat) {
  std::vector<std::array<std::int32_t, 3>> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

// A dataset of any leading length whose trailing dimensions must equal `trailing`
// (0 = any); all of it, or only row `row` of its leading axis.
template <typename T>
std::vector<T> read_rows(const InputFile& in, const std::string& name, const Dims& trailing,
                         Dims* full_shape = nullptr, std::optional<hsize_t> row = std::nullopt) {
  const InputDataset d(in, name, {});
  const Dims& dims = d.shape;
  bool ok = dims.size() == trailing.size() + 1;
  for (std::size_t i = 0; ok && i < trailing.size(); ++i) ok = trailing[i] == 0 || dims[i + 1] == trailing[i];
  if (!ok) {
    throw Failure(name + " has shape " + shape_text(dims) + ", expected rank " + std::to_string(trailing.size() + 1) +
                  " with trailing " + shape_text(trailing));
  }
  if (full_shape) *full_shape = dims;
  if (!row) return d.all<T>();
  if (*row >= dims[0]) throw Failure(name + " has no row " + std::to_string(*row));
  return d.row<T>(*row);
}

// Number of snapshots in the file (checks the grains' position table's shape).
hsize_t snapshot_count_of(const InputFile& in) {
  const InputDataset position(in, grains("position/value"), {});
  const Dims& shape = position.shape;
  if (shape.size() != 3 || shape[2] != 3) {
    throw Failure(position.name + " has shape " + shape_text(shape) + ", expected [T, N, 3]");
  }
  if (shape[0] == 0) throw Failure("no snapshot");
  return shape[0];
}

// The grains' diameters: grain_diameter for a monodisperse file, per-grain diameters
// (and grain_diameter 1) for a sized one: diameters that differ, or masses other than 1
// (a monodisperse file has m = 1 at every diameter, also while its grains inflated).
void read_sizes(const InputFile& in, hsize_t n, StateRecord& s) {
  const auto diameters = InputDataset(in, grains("diameter"), {n}).all<double>();
  if (!diameters.empty()) s.grain_diameter = diameters[0];
  bool sized = false;
  for (double d : diameters) sized |= d != diameters[0];
  if (!sized && in.has(grains("mass")))
    for (double m : InputDataset(in, grains("mass"), {n}).all<double>()) sized |= m != 1;
  if (!sized) return;
  for (double d : diameters)
    if (!(d > 0 && std::isfinite(d))) throw Failure(grains("diameter") + ": a diameter is not a number > 0");
  s.diameter = diameters;
  s.grain_diameter = 1;
}

// The grains of snapshot `frame` (of `frames`).
void read_grains(const InputFile& in, hsize_t frame, hsize_t frames, StateRecord& s) {
  const InputDataset position(in, grains("position/value"), {});
  const Dims& shape = position.shape;
  const hsize_t n = shape[1];
  s.position = to_triples(position.row<double>(frame));
  s.image = to_int_triples(InputDataset(in, grains("image/value"), shape).row<std::int32_t>(frame));
  s.velocity = to_triples(InputDataset(in, grains("velocity/value"), shape).row<double>(frame));
  s.angular_velocity = to_triples(InputDataset(in, grains("angular_velocity/value"), shape).row<double>(frame));
  s.step = InputDataset(in, grains("position/step"), {frames}).row<std::int64_t>(frame).at(0);
  s.time = InputDataset(in, grains("position/time"), {frames}).row<double>(frame).at(0);
  const auto edges = InputDataset(in, grains("box/edges"), {3}).all<double>();
  s.box = {edges[0], edges[1], edges[2]};
  read_sizes(in, n, s);
}

std::vector<Triple> read_positions(const InputFile& in, const char* group) {
  const InputDataset positions(in, layout::path(group, "position"), {});
  if (positions.shape.size() != 2 || positions.shape[1] != 3) {
    throw Failure(positions.name + " has shape " + shape_text(positions.shape) + ", expected [n, 3]");
  }
  return to_triples(positions.all<double>());
}

// Fixed grains, with their diameters when the file has them.
void read_fixed_grains(const InputFile& in, StateRecord& s) {
  if (!in.has(layout::fixed_grains)) return;
  s.fixed_grains = read_positions(in, layout::fixed_grains);
  const std::string diameter = layout::path(layout::fixed_grains, "diameter");
  if (in.has(diameter)) s.fixed_diameter = InputDataset(in, diameter, {s.fixed_grains.size()}).all<double>();
}

PlateMotion read_motion(const InputFile& in, hsize_t frame, hsize_t frames) {
  const auto image = InputDataset(in, top("motion_image/value"), {frames, 2}).row<std::int64_t>(frame);
  const auto fraction = InputDataset(in, top("motion_fraction/value"), {frames, 2}).row<double>(frame);
  const auto velocity = InputDataset(in, top("motion_velocity/value"), {frames, 2}).row<double>(frame);
  PlateMotion motion;
  motion.image = {image[0], image[1]};
  motion.frac = {fraction[0], fraction[1]};
  motion.velocity = {velocity[0], velocity[1]};
  return motion;
}

void read_plates(const InputFile& in, hsize_t frame, hsize_t frames, StateRecord& s) {
  if (in.has(layout::bottom_plate)) s.bottom_plate = read_positions(in, layout::bottom_plate);
  read_fixed_grains(in, s);
  if (!in.has(layout::top_plate)) return;
  s.top_plate_reference = read_positions(in, layout::top_plate);
  const Handle group = in.group(layout::top_plate);
  s.top_mass = read_scalar_attribute<double>(group.get(), layout::top_plate, "top_mass");
  s.top = read_motion(in, frame, frames);
}

nlohmann::json json_attribute(const InputFile& in, const char* object, const char* name) {
  const Handle group = in.group(object);
  const std::string text = read_string_attribute(group.get(), object, name);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw Failure(std::string(object) + " attribute " + name + " is not valid JSON");
  }
}

bool has_attribute(const InputFile& in, const char* object, const char* name) {
  return in.has(object) && H5Aexists_by_name(in.id(), object, name, H5P_DEFAULT) > 0;
}

template <typename T>
T scene_value(const nlohmann::json& scene, const char* section, const char* key) {
  try {
    return scene.at(section).at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Failure(std::string("/parameters scene has no usable ") + section + "." + key);
  }
}

// A read that failed inside the HDF5 library carries the library's own words for the
// damage ("cannot open group /parameters (incorrect metadata checksum after all read
// attempts)"), which tell a user nothing they can act on: say it is damaged instead.
// h5::fail() is the only source of such messages: "cannot <what> <object> (<cause>)".
std::string plain_reason(const std::string& what) {
  if (what.rfind("cannot ", 0) == 0 && what.back() == ')')
    if (const auto cause = what.find(" ("); cause != std::string::npos)
      return what.substr(0, cause) + ": the file is damaged or cut short";
  return what;
}

}  // namespace

struct RunFileReader::Impl {
  explicit Impl(const std::string& file_path) : path(file_path), in(open_hdf5_file(file_path)) {}

  template <typename Read>
  auto guard(Read&& read) const -> decltype(read()) {
    quiet_hdf5();
    try {
      return read();
    } catch (const Failure& e) {
      throw InputError(path + ": " + plain_reason(e.what()) + " (expected a jamsim run file)");
    }
  }

  std::string path;
  InputFile in;
};

RunFileReader::RunFileReader(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
RunFileReader::~RunFileReader() = default;

const std::string& RunFileReader::path() const { return impl_->path; }

nlohmann::json RunFileReader::effective_scene() const {
  return impl_->guard([&] { return json_attribute(impl_->in, layout::parameters, "scene"); });
}

Scene RunFileReader::scene() const {
  const nlohmann::json stored = effective_scene();
  try {
    return scene_from_json(stored);
  } catch (const std::exception& e) {
    throw InputError(impl_->path + ": /parameters scene: " + e.what());
  }
}

RunParameters RunFileReader::parameters() const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    const nlohmann::json scene = json_attribute(in, layout::parameters, "scene");
    RunParameters p;
    p.sigma = scene_value<double>(scene, "protocol", "sigma");
    p.protocol = scene_value<std::string>(scene, "protocol", "type");
    p.mu = scene_value<double>(scene, "contact", "mu");
    p.phi = scene_value<double>(scene, "system", "phi");
    p.seed = scene_value<std::uint64_t>(scene, "system", "seed");
    p.box = scene_value<std::array<double, 3>>(scene, "system", "box");
    // The achieved φ is a property of the packing, reported by the preparation.
    if (has_attribute(in, layout::jammap, "summary")) {
      const nlohmann::json summary = json_attribute(in, layout::jammap, "summary");
      const nlohmann::json preparation = summary.value("preparation", nlohmann::json::object());
      if (preparation.contains("phi") && preparation["phi"].is_number()) {
        p.phi_achieved = preparation["phi"].get<double>();
      } else if (summary.contains("phi") && summary["phi"].is_number()) {
        p.phi_achieved = summary["phi"].get<double>();
      }
      if (summary.contains("settle_end") && summary["settle_end"].is_number())
        p.settle_end = summary["settle_end"].get<double>();
    }
    return p;
  });
}

std::vector<SeriesRow> RunFileReader::series() const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    const auto steps = InputDataset(in, layout::path(layout::series_clock, "step"), {}).all<std::int64_t>();
    const auto times = InputDataset(in, layout::path(layout::series_clock, "time"), {}).all<double>();
    std::vector<SeriesRow> rows(steps.size());
    for (std::size_t r = 0; r < steps.size(); ++r) {
      rows[r].step = steps[r];
      rows[r].time = times[r];
    }
    for (const layout::SeriesField& field : layout::series_fields()) {
      const auto values = InputDataset(in, layout::series_element(field) + "/value", {}).all<double>();
      std::size_t width = 1;
      for (const std::size_t d : field.shape) width *= d;
      if (values.size() != width * steps.size())
        throw Failure(std::string("series ") + field.name + " has the wrong length");
      for (std::size_t r = 0; r < steps.size(); ++r) {
        // The field's accessor points into the row; the row itself is ours to fill.
        double* target = const_cast<double*>(field.values(rows[r]));
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(r * width), width, target);
      }
    }
    return rows;
  });
}

PlateSeries RunFileReader::plate_series() const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    const std::string position = layout::path(layout::observables, "plate_position");
    PlateSeries s;
    s.displacement = to_pairs(read_rows<double>(in, position + "/value", {2}));
    s.time = read_rows<double>(in, position + "/time", {});
    s.applied_stress = to_pairs(read_rows<double>(in, layout::path(layout::observables, "applied_stress/value"), {2}));
    if (s.time.size() != s.displacement.size() || s.applied_stress.size() != s.displacement.size()) {
      throw Failure("/observables: plate_position, its time and applied_stress have different lengths");
    }
    if (s.time.empty()) throw Failure("/observables/plate_position is empty (no series rows)");
    return s;
  });
}

StateRecord RunFileReader::final_state() const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    StateRecord state;
    const hsize_t frames = snapshot_count_of(in);
    read_grains(in, frames - 1, frames, state);
    read_plates(in, frames - 1, frames, state);
    return state;
  });
}

namespace {

// Snapshot index counted from 0, negative from the end (-1 = last), checked.
hsize_t snapshot_row(const InputFile& in, long index, std::size_t* snapshots) {
  Dims shape;
  read_rows<double>(in, grains("position/time"), {}, &shape);
  *snapshots = shape.at(0);
  if (*snapshots == 0) throw Failure("no snapshot in /particles/grains/position");
  const long count = static_cast<long>(*snapshots);
  const long k = index < 0 ? count + index : index;
  if (k < 0 || k >= count) {
    throw Failure("no snapshot " + std::to_string(index) + " (the file has " + std::to_string(count) + ")");
  }
  return static_cast<hsize_t>(k);
}

// The contacts of snapshot `row`, their ids checked against the particle count.
std::vector<ContactRecord> read_contacts(const InputFile& in, hsize_t row, std::size_t particle_count) {
  Dims contact_shape;
  const auto ids = read_rows<std::int64_t>(in, value_of(layout::contacts), {0, 2}, &contact_shape, row);
  const auto normal = read_rows<double>(in, value_of(layout::contact_normal_force), {0, 3}, nullptr, row);
  const auto tangential = read_rows<double>(in, value_of(layout::contact_tangential_force), {0, 3}, nullptr, row);
  const auto listed = read_rows<std::int64_t>(in, value_of(layout::contact_count), {}, nullptr, row).at(0);
  const std::size_t width = contact_shape.at(1);
  if (listed < 0 || static_cast<std::size_t>(listed) > width || normal.size() != 3 * width ||
      tangential.size() != 3 * width) {
    throw Failure("contact count and contact arrays disagree at snapshot " + std::to_string(row));
  }
  const auto particles = static_cast<std::int64_t>(particle_count);
  std::vector<ContactRecord> contacts;
  for (std::size_t c = 0; c < static_cast<std::size_t>(listed); ++c) {
    ContactRecord r;
    r.pair = {ids[2 * c], ids[2 * c + 1]};
    if (r.pair[0] < 0 || r.pair[1] < 0 || r.pair[0] >= particles || r.pair[1] >= particles) {
      throw Failure("contact " + std::to_string(c) + " at snapshot " + std::to_string(row) + " names no particle");
    }
    r.normal_force = {normal[3 * c], normal[3 * c + 1], normal[3 * c + 2]};
    r.tangential_force = {tangential[3 * c], tangential[3 * c + 1], tangential[3 * c + 2]};
    contacts.push_back(r);
  }
  return contacts;
}

std::size_t particle_count(const StateRecord& s) {
  return s.position.size() + s.bottom_plate.size() + s.top_plate_reference.size() + s.fixed_grains.size();
}

}  // namespace

ContactNetwork RunFileReader::contact_network(long index) const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    ContactNetwork net;
    const hsize_t row = snapshot_row(in, index, &net.snapshots);
    net.snapshot = static_cast<std::size_t>(row);
    StateRecord& s = net.state;
    s.position = to_triples(read_rows<double>(in, grains("position/value"), {0, 3}, nullptr, row));
    s.time = read_rows<double>(in, grains("position/time"), {}, nullptr, row).at(0);
    const auto edges = read_rows<double>(in, grains("box/edges"), {});
    if (edges.size() != 3) throw Failure("/particles/grains/box/edges must hold 3 values");
    s.box = {edges[0], edges[1], edges[2]};
    if (in.has(layout::path(layout::bottom_plate, "position"))) {
      s.bottom_plate = to_triples(read_rows<double>(in, layout::path(layout::bottom_plate, "position"), {3}));
    }
    if (in.has(top("position"))) {
      s.top_plate_reference = to_triples(read_rows<double>(in, top("position"), {3}));
      const auto image = read_rows<std::int64_t>(in, top("motion_image/value"), {2}, nullptr, row);
      const auto frac = read_rows<double>(in, top("motion_fraction/value"), {2}, nullptr, row);
      s.top.image = {image[0], image[1]};
      s.top.frac = {frac[0], frac[1]};
    }
    read_fixed_grains(in, s);
    read_sizes(in, s.position.size(), s);
    net.contacts = read_contacts(in, row, particle_count(s));
    return net;
  });
}

std::size_t RunFileReader::snapshot_count() const {
  return impl_->guard([&]() -> std::size_t {
    const InputFile& in = impl_->in;
    return in.has(grains("position/value")) ? snapshot_count_of(in) : 0;
  });
}

Snapshot RunFileReader::snapshot(long index) const {
  return impl_->guard([&] {
    const InputFile& in = impl_->in;
    Snapshot snap;
    ContactNetwork& net = snap.network;
    const hsize_t row = snapshot_row(in, index, &net.snapshots);
    net.snapshot = static_cast<std::size_t>(row);
    read_grains(in, row, net.snapshots, net.state);
    read_plates(in, row, net.snapshots, net.state);
    snap.grain_diameters = InputDataset(in, grains("diameter"), {net.state.position.size()}).all<double>();
    net.contacts = read_contacts(in, row, particle_count(net.state));
    return snap;
  });
}

RunHistory RunFileReader::history() const {
  RunHistory h = impl_->guard([&] {
    const InputFile& in = impl_->in;
    RunHistory history;
    // A run checkpointed before its first snapshot has series rows only.
    const hsize_t frames = in.has(grains("position/value")) ? snapshot_count_of(in) : 0;
    for (hsize_t f = 0; f < frames; ++f) {
      const InputDataset pairs(in, value_of(layout::contacts), {});
      const InputDataset normal(in, value_of(layout::contact_normal_force), {});
      const InputDataset tangential(in, value_of(layout::contact_tangential_force), {});
      const auto counts = InputDataset(in, value_of(layout::contact_count), {frames}).all<std::int64_t>();
      StateRecord s;
      read_grains(in, f, frames, s);
      if (in.has(layout::top_plate)) s.top = read_motion(in, f, frames);
      history.snapshots.push_back(std::move(s));
      const auto p = pairs.row<std::int64_t>(f);
      const auto fn = normal.row<double>(f), ft = tangential.row<double>(f);
      std::vector<ContactRecord> contacts(static_cast<std::size_t>(counts[f]));
      for (std::size_t c = 0; c < contacts.size(); ++c) {
        contacts[c].pair = {p[2 * c], p[2 * c + 1]};
        contacts[c].normal_force = {fn[3 * c], fn[3 * c + 1], fn[3 * c + 2]};
        contacts[c].tangential_force = {ft[3 * c], ft[3 * c + 1], ft[3 * c + 2]};
      }
      history.contacts.push_back(std::move(contacts));
    }
    return history;
  });
  h.series = series();
  return h;
}

}  // namespace jammap
