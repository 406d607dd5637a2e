// Writing run and packing files on the HDF5 C API, laid out along H5MD 1.1
// (run_file_layout.h). Each instant is stored once (one clock per sampling schedule,
// shared by hard links), so the elements cannot disagree about it.
//
// Strings are fixed-length, null-terminated UTF-8: no global heap, so the bytes of a
// file depend only on the calls that made it. Plate particles get mass 1 like grains;
// the top plate's rigid-body mass is the top_mass attribute.
//
// The HDF5 library used here is serial: a writer must not be used from several
// threads at once.
#include "run_file.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "build_info.h"
#include "hdf5_io.h"
#include "run_file_layout.h"

namespace jammap {
namespace {

using namespace h5;

constexpr hsize_t kSeriesChunkRows = 1024;    // ~100 chunks per column for 1e5 rows
constexpr hsize_t kFrameChunkRows = 1;        // per-particle snapshot data: one frame a chunk
constexpr hsize_t kSmallFrameChunkRows = 64;  // clocks, counts, plate motion: tiny rows
constexpr hsize_t kContactChunkWidth = 1024;  // contacts per chunk along the padded axis

constexpr const char* kGrains = layout::grains;
constexpr const char* kBottomPlate = layout::bottom_plate;
constexpr const char* kTopPlate = layout::top_plate;

// ---- extensible tables ---------------------------------------------------------

// An extensible dataset [rows, ...] that grows by one row per append. The trailing
// dimensions are fixed, except in a `ragged` table (contact lists), whose first
// trailing dimension widens to the widest row so far; the remainder of narrower
// rows reads as the fill value.
template <typename T>
class Table {
 public:
  // `unit`: the H5MD unit attribute, in the reduced units of docs/scene.md ("1": a
  // pure number, a count or an index).
  Table(hid_t file, std::string name, const char* unit, const Dims& row_shape, hsize_t chunk_rows, T fill,
        bool ragged = false)
      : name_(std::move(name)), ragged_(ragged) {
    Dims max_shape{H5S_UNLIMITED};
    Dims chunk{chunk_rows};
    extent_ = {0};
    for (std::size_t i = 0; i < row_shape.size(); ++i) {
      const bool widens = ragged && i == 0;
      extent_.push_back(widens ? 0 : row_shape[i]);
      // HDF5 wants chunk <= max and chunk > 0, so an empty axis (no grains) is unlimited.
      max_shape.push_back(widens || row_shape[i] == 0 ? H5S_UNLIMITED : row_shape[i]);
      chunk.push_back(widens ? kContactChunkWidth : std::max<hsize_t>(row_shape[i], 1));
    }
    const Handle dcpl = untimed_creation(H5P_DATASET_CREATE);
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "cannot set chunking for", name_);
    check(H5Pset_fill_value(dcpl.get(), Hdf5Type<T>::memory(), &fill), "cannot set fill value for", name_);
    // Fill whole chunks when they are allocated, so no byte of a chunk is left to chance.
    check(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC), "cannot set fill time for", name_);
    const Handle space = dataspace(extent_, max_shape);
    // A table of one row per chunk (per-particle frames, contacts) writes each chunk
    // once, whole, and never reads it back: HDF5's chunk cache (1 MB per dataset) would
    // only hold the last frame of every such dataset until the file closes, ~225 B per
    // particle at 4e4 grains at the run's peak. Without it the chunks go straight to the
    // (in-memory) file: the same content, at other addresses.
    const Handle dapl = checked(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose, "cannot create a property list");
    if (chunk_rows == 1)
      check(H5Pset_chunk_cache(dapl.get(), 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT), "cannot set the chunk cache of", name_);
    dataset_ =
        checked(H5Dcreate2(file, name_.c_str(), Hdf5Type<T>::file(), space.get(), H5P_DEFAULT, dcpl.get(), dapl.get()),
                H5Dclose, "cannot create dataset", name_);
    write_string_attribute(dataset_.get(), "unit", unit);
  }

  void append(const T* row) { append(row, ragged_ ? extent_[1] : 0); }

  // A row of a ragged table, `width` entries of `columns` values each, written one
  // chunk (kContactChunkWidth entries) at a time: fill(first, count, out) puts entries
  // [first, first + count) into `out`. The row is never whole in memory beside its
  // source (a frame's contact records, 64 B each). The chunks are allocated in the
  // order one whole-row write allocates them.
  template <class Fill>
  void append_in_chunks(hsize_t width, hsize_t columns, Fill&& fill) {
    Dims grown = extent_;
    grown[0] += 1;
    grown[1] = std::max(grown[1], width);
    check(H5Dset_extent(dataset_.get(), grown.data()), "cannot extend", name_);
    const hsize_t row = extent_[0];
    extent_ = grown;
    std::vector<T> buffer;
    for (hsize_t first = 0; first < width; first += kContactChunkWidth) {
      const hsize_t count = std::min(kContactChunkWidth, width - first);
      buffer.resize(count * columns);
      fill(first, count, buffer.data());
      const Dims start{row, first, 0}, shape{1, count, columns};
      const Handle file_space = checked(H5Dget_space(dataset_.get()), H5Sclose, "no dataspace for", name_);
      check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, shape.data(), nullptr),
            "cannot select a row of", name_);
      const Handle memory_space = dataspace(shape);
      check(H5Dwrite(dataset_.get(), Hdf5Type<T>::memory(), memory_space.get(), file_space.get(), H5P_DEFAULT,
                     buffer.data()),
            "cannot write", name_);
    }
  }

  // `width`: entries of the ragged axis in this row (ignored for regular tables).
  void append(const T* row, hsize_t width) {
    Dims grown = extent_;
    grown[0] += 1;
    Dims count = grown;
    count[0] = 1;
    if (ragged_) {
      grown[1] = std::max(grown[1], width);
      count[1] = width;
    }
    Dims start(grown.size(), 0);
    start[0] = extent_[0];
    check(H5Dset_extent(dataset_.get(), grown.data()), "cannot extend", name_);
    extent_ = grown;
    if (element_count(count) == 0) return;
    const Handle file_space = checked(H5Dget_space(dataset_.get()), H5Sclose, "no dataspace for", name_);
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
          "cannot select a row of", name_);
    const Handle memory_space = dataspace(count);
    check(H5Dwrite(dataset_.get(), Hdf5Type<T>::memory(), memory_space.get(), file_space.get(), H5P_DEFAULT, row),
          "cannot write", name_);
  }

 private:
  std::string name_;
  bool ragged_ = false;
  Dims extent_;
  Handle dataset_;
};

// The step and time datasets of one sampling schedule, stored in `owner` and shared
// by hard links with every element sampled on the same schedule.
class Clock {
 public:
  Clock(hid_t file, const std::string& owner, hsize_t chunk_rows)
      : file_(file),
        owner_(created_group(file, owner)),
        step_(file, owner + "/step", "1", {}, chunk_rows, std::int64_t{0}),
        time_(file, owner + "/time", "tau", {}, chunk_rows, 0.0) {}

  void share_with(const std::string& group) const {
    hard_link(file_, owner_ + "/step", group + "/step");
    hard_link(file_, owner_ + "/time", group + "/time");
  }

  void tick(std::int64_t step, double time) {
    step_.append(&step);
    time_.append(&time);
  }

 private:
  hid_t file_;
  std::string owner_;
  Table<std::int64_t> step_;
  Table<double> time_;
};

// An H5MD time-dependent element on an existing clock: group {step, time, value}.
template <typename T>
Table<T> element(hid_t file, const std::string& group, const char* unit, const Clock& clock, const Dims& row_shape,
                 hsize_t chunk_rows,
                 T fill, bool ragged = false) {
  make_group(file, group);
  clock.share_with(group);
  return Table<T>(file, group + "/value", unit, row_shape, chunk_rows, fill, ragged);
}

// ---- the series ----------------------------------------------------------------

class SeriesTables {
 public:
  explicit SeriesTables(hid_t file) : clock_(file, layout::series_clock, kSeriesChunkRows) {
    for (const layout::SeriesField& field : layout::series_fields()) {
      const std::string group = layout::series_element(field);
      if (group != layout::series_clock) {
        make_group(file, group);
        clock_.share_with(group);
      }
      columns_.emplace_back(file, group + "/value", field.unit, Dims(field.shape.begin(), field.shape.end()), kSeriesChunkRows,
                            0.0);
    }
  }

  void append(const SeriesRow& row) {
    clock_.tick(row.step, row.time);
    const auto& fields = layout::series_fields();
    for (std::size_t i = 0; i < fields.size(); ++i) columns_[i].append(fields[i].values(row));
  }

 private:
  Clock clock_;
  std::vector<Table<double>> columns_;  // in layout::series_fields() order
};

// ---- snapshots -----------------------------------------------------------------

template <typename T>
const T* flat(const std::vector<std::array<T, 3>>& values) {
  static_assert(sizeof(std::array<T, 3>) == 3 * sizeof(T), "triples must be packed");
  return values.empty() ? nullptr : values.front().data();
}

std::string top(const char* name) { return std::string(kTopPlate) + "/" + name; }
std::string grains(const char* name) { return std::string(kGrains) + "/" + name; }

class MotionTables {
 public:
  MotionTables(hid_t file, const Clock& clock)
      : image_(element<std::int64_t>(file, top("motion_image"), "1", clock, {2}, kSmallFrameChunkRows, 0)),
        fraction_(element<double>(file, top("motion_fraction"), "D", clock, {2}, kSmallFrameChunkRows, 0.0)),
        velocity_(element<double>(file, top("motion_velocity"), "D/tau", clock, {2}, kSmallFrameChunkRows, 0.0)) {}

  void append(const PlateMotion& motion) {
    image_.append(motion.image.data());
    fraction_.append(motion.frac.data());
    velocity_.append(motion.velocity.data());
  }

 private:
  Table<std::int64_t> image_;
  Table<double> fraction_;
  Table<double> velocity_;
};

class SnapshotTables {
 public:
  SnapshotTables(hid_t file, hsize_t n, bool top_plate)
      : clock_(file, grains("position"), kSmallFrameChunkRows),
        position_(file, grains("position/value"), "D", {n, 3}, kFrameChunkRows, 0.0),
        image_(element<std::int32_t>(file, grains("image"), "1", clock_, {n, 3}, kFrameChunkRows, 0)),
        velocity_(element<double>(file, grains("velocity"), "D/tau", clock_, {n, 3}, kFrameChunkRows, 0.0)),
        angular_velocity_(element<double>(file, grains("angular_velocity"), "1/tau", clock_, {n, 3}, kFrameChunkRows, 0.0)),
        pairs_(element<std::int64_t>(file, layout::contacts, "1", clock_, {0, 2}, kFrameChunkRows, -1, true)),
        normal_force_(element<double>(file, layout::contact_normal_force, "m D/tau^2", clock_, {0, 3}, kFrameChunkRows,
                                      std::numeric_limits<double>::quiet_NaN(), true)),
        tangential_force_(element<double>(file, layout::contact_tangential_force, "m D/tau^2", clock_, {0, 3},
                                          kFrameChunkRows, std::numeric_limits<double>::quiet_NaN(), true)),
        count_(element<std::int64_t>(file, layout::contact_count, "1", clock_, {}, kSmallFrameChunkRows, 0)) {
    if (top_plate) motion_.emplace(file, clock_);
  }

  // A snapshot in two parts: the state (which ticks the clock), then its contacts.
  void append_state(const StateRecord& state) {
    clock_.tick(state.step, state.time);
    position_.append(flat(state.position));
    image_.append(flat(state.image));
    velocity_.append(flat(state.velocity));
    angular_velocity_.append(flat(state.angular_velocity));
    if (motion_) motion_->append(state.top);
  }

  // The same, an array at a time: each filled into `frame`, written and released
  // before the next (RunFileWriter::append_snapshot_state). The calls to HDF5 are
  // append_state's, in its order, so the file is the same.
  void append_state(StateRecord& frame, std::size_t n, const RunFileWriter::GrainArrayFill& fill) {
    // Fill one array of the frame, check its length, write it and release it.
    auto one = [&](GrainArray which, auto& values, auto& dataset, const char* what) {
      fill(which, frame);
      if (values.size() != n)
        throw Failure(std::string("state array ") + what + " has " + std::to_string(values.size()) +
                      " entries for " + std::to_string(n) + " grains");
      dataset.append(flat(values));
      std::remove_reference_t<decltype(values)>().swap(values);
    };
    clock_.tick(frame.step, frame.time);
    one(GrainArray::position, frame.position, position_, "position");
    one(GrainArray::image, frame.image, image_, "image");
    one(GrainArray::velocity, frame.velocity, velocity_, "velocity");
    one(GrainArray::angular_velocity, frame.angular_velocity, angular_velocity_, "angular_velocity");
    if (motion_) motion_->append(frame.top);
  }

  // Straight from the records, a chunk at a time (no flat copy of the whole list).
  void append_contacts(const std::vector<ContactRecord>& contacts) {
    const hsize_t m = contacts.size();
    const ContactRecord* c = contacts.data();
    pairs_.append_in_chunks(m, 2, [&](hsize_t first, hsize_t count, std::int64_t* out) {
      for (hsize_t k = 0; k < count; ++k, out += 2) std::copy_n(c[first + k].pair.data(), 2, out);
    });
    normal_force_.append_in_chunks(m, 3, [&](hsize_t first, hsize_t count, double* out) {
      for (hsize_t k = 0; k < count; ++k, out += 3) std::copy_n(c[first + k].normal_force.data(), 3, out);
    });
    tangential_force_.append_in_chunks(m, 3, [&](hsize_t first, hsize_t count, double* out) {
      for (hsize_t k = 0; k < count; ++k, out += 3) std::copy_n(c[first + k].tangential_force.data(), 3, out);
    });
    const auto count = static_cast<std::int64_t>(m);
    count_.append(&count);
  }

 private:
  Clock clock_;
  Table<double> position_;
  Table<std::int32_t> image_;
  Table<double> velocity_;
  Table<double> angular_velocity_;
  Table<std::int64_t> pairs_;
  Table<double> normal_force_;
  Table<double> tangential_force_;
  Table<std::int64_t> count_;
  std::optional<MotionTables> motion_;
};

// ---- the file as a whole --------------------------------------------------------

std::string creator_version() { return std::string(JAMMAP_VERSION) + " (" + JAMMAP_GIT_SHA + ")"; }

}  // namespace

// ---- writer ---------------------------------------------------------------------

struct RunFileWriter::Impl {
  Impl(const std::string& final_path, const std::string& kind)
      : path(final_path), file(create_memory_file(&image)) {
    write_header(kind);
  }

  // Declaration order is destruction order reversed: tables close before the file.
  // The file lives in memory until commit() publishes it, so a writer destroyed
  // without commit() (an error, a signal) leaves nothing on disk.
  std::string path;
  MemoryImage image;  // the file's bytes (the driver's buffer); outlives `file`
  Handle file;
  std::optional<nlohmann::json> timing;
  bool broken = false;
  bool committed = false;
  bool contacts_due = false;  // a snapshot's state is written, its contacts not yet
  bool parameters_written = false;
  bool plates_written = false;
  bool has_top_plate = false;
  std::optional<Triple> box;
  std::optional<std::size_t> grain_count;
  double grain_diameter = 0;
  std::optional<SeriesTables> series;
  std::optional<SnapshotTables> snapshots;

  // Runs one public operation: failures name the file, and leave the writer unusable
  // so that a half-written file can never be committed.
  template <typename Action>
  void guard(Action&& action) {
    quiet_hdf5();
    if (committed) throw InputError(path + ": writer already committed");
    if (broken) throw InputError(path + ": writer unusable after an earlier error");
    try {
      action();
    } catch (const Failure& e) {
      broken = true;
      throw InputError(path + ": " + e.what());
    } catch (...) {
      broken = true;
      throw;
    }
  }

  void write_header(const std::string& kind) {
    const Handle h5md = make_group(file.get(), layout::h5md);
    const std::int32_t version[2] = {1, 1};
    write_attribute<std::int32_t>(h5md.get(), "version", {2}, version);
    const Handle author = make_group(file.get(), layout::path(layout::h5md, "author"));
    write_string_attribute(author.get(), "name", "jammap");
    const Handle creator = make_group(file.get(), layout::path(layout::h5md, "creator"));
    write_string_attribute(creator.get(), "name", "jammap");
    write_string_attribute(creator.get(), "version", creator_version());
    const Handle jammap = make_group(file.get(), layout::jammap);
    write_string_attribute(jammap.get(), "kind", kind);
  }

  void write_parameters(const nlohmann::json& scene, std::uint64_t seed) {
    if (parameters_written) throw Failure("parameters already written");
    std::string text;
    try {
      text = scene.dump(2);
    } catch (const nlohmann::json::exception& e) {
      throw Failure(std::string("effective scene is not serialisable: ") + e.what());
    }
    const Handle parameters = make_group(file.get(), layout::parameters);
    write_string_attribute(parameters.get(), "scene", text);
    write_attribute<std::uint64_t>(parameters.get(), "seed", {}, &seed);
    write_string_attribute(parameters.get(), "version", JAMMAP_VERSION);
    write_string_attribute(parameters.get(), "git_sha", JAMMAP_GIT_SHA);
    write_string_dataset(file.get(), layout::scene_dataset, text, "none (JSON text)");
    parameters_written = true;
  }

  // The box is time-independent: written once, and every later state must agree.
  void use_box(const Triple& edges, bool periodic_z) {
    if (box) {
      if (*box != edges) throw Failure("box edges changed; a file holds one box");
      return;
    }
    const Handle group = make_group(file.get(), grains("box"));
    const std::int32_t dimension = 3;
    write_attribute<std::int32_t>(group.get(), "dimension", {}, &dimension);
    write_strings_attribute(group.get(), "boundary", {"periodic", "periodic", periodic_z ? "periodic" : "none"}, false);
    write_fixed<double>(file.get(), grains("box/edges"), {3}, edges.data(), "D");
    box = edges;
  }

  void use_grain_count(std::size_t n) {
    if (grain_count && *grain_count != n) {
      throw Failure("grain count changed from " + std::to_string(*grain_count) + " to " + std::to_string(n) +
                    "; a file holds a fixed number of grains");
    }
    grain_count = n;
  }

  void write_plates(const StateRecord& state) {
    if (plates_written || snapshots) {
      throw Failure("plates must be written once, before the first snapshot");
    }
    use_box(state.box, state.periodic_z);
    use_grain_count(state.position.size());
    const auto n = static_cast<std::int64_t>(state.position.size());
    const auto nb = static_cast<std::int64_t>(state.bottom_plate.size());
    if (!state.bottom_plate.empty()) write_plate(kBottomPlate, state.bottom_plate, n);
    if (!state.top_plate_reference.empty()) {
      write_plate(kTopPlate, state.top_plate_reference, n + nb);
      const Handle group = make_group(file.get(), kTopPlate);
      write_attribute<double>(group.get(), "top_mass", {}, &state.top_mass);
      has_top_plate = true;
    }
    const auto nt = static_cast<std::int64_t>(state.top_plate_reference.size());
    if (!state.fixed_grains.empty()) {
      write_plate(layout::fixed_grains, state.fixed_grains, n + nb + nt);
      // Their diameters, only when they are not all D = 1 (older files have none).
      if (!state.fixed_diameter.empty())
        write_fixed<double>(file.get(), layout::path(layout::fixed_grains, "diameter"), {state.fixed_diameter.size()},
                            state.fixed_diameter.data(), "D");
    }
    plates_written = true;
  }

  void write_plate(const std::string& group, const std::vector<Triple>& positions, std::int64_t first_id) {
    make_group(file.get(), group);
    hard_link(file.get(), grains("box"), group + "/box");  // H5MD: a box in every particles group
    write_fixed<double>(file.get(), group + "/position", {positions.size(), 3}, flat(positions), "D");
    write_particle_constants(group, positions.size(), first_id, 1.0);
  }

  void write_particle_constants(const std::string& group, std::size_t count, std::int64_t first_id, double mass,
                                const std::vector<double>* per_particle_mass = nullptr) {
    std::vector<std::int64_t> ids(count);
    for (std::size_t i = 0; i < count; ++i) ids[i] = first_id + static_cast<std::int64_t>(i);
    const std::vector<double> masses = per_particle_mass ? *per_particle_mass : std::vector<double>(count, mass);
    write_fixed<std::int64_t>(file.get(), group + "/id", {count}, ids.data(), "1");
    write_fixed<double>(file.get(), group + "/mass", {count}, masses.data(), "m");
  }

  static void require_grain_arrays(const StateRecord& s) {
    const std::size_t n = s.position.size();
    if (s.image.size() != n || s.velocity.size() != n || s.angular_velocity.size() != n) {
      throw Failure("state has " + std::to_string(n) + " positions but " + std::to_string(s.image.size()) +
                    " images, " + std::to_string(s.velocity.size()) + " velocities and " +
                    std::to_string(s.angular_velocity.size()) + " angular velocities");
    }
  }

  // The first snapshot fixes what is time-independent: grain count, diameter,
  // ids and masses, and (if write_plates was not called) the plates.
  void start_snapshots(const StateRecord& s) {
    if (!plates_written) write_plates(s);
    use_grain_count(s.position.size());
    grain_diameter = s.grain_diameter;
    const std::size_t n = s.position.size();
    // Sized grains: each one's diameter and mass m = d^3 (docs/scene.md); otherwise D, m = 1.
    std::vector<double> diameters(n, s.grain_diameter), masses;
    if (!s.diameter.empty()) {
      if (s.diameter.size() != n) throw Failure("state has " + std::to_string(n) + " grains but " +
                                                std::to_string(s.diameter.size()) + " diameters");
      for (std::size_t i = 0; i < n; ++i) {
        diameters[i] = s.grain_diameter * s.diameter[i];
        masses.push_back(s.diameter[i] * s.diameter[i] * s.diameter[i]);
      }
    }
    write_particle_constants(kGrains, n, 0, 1.0, s.diameter.empty() ? nullptr : &masses);
    write_fixed<double>(file.get(), grains("diameter"), {n}, diameters.data(), "D");
    snapshots.emplace(file.get(), n, has_top_plate);
  }

  void append_snapshot(const StateRecord& s, const std::vector<ContactRecord>& contacts) {
    append_snapshot_state(s);
    append_snapshot_contacts(contacts);
  }

  void append_snapshot_contacts(const std::vector<ContactRecord>& contacts) {
    if (!contacts_due) throw Failure("contacts of a snapshot whose state was not written first");
    snapshots->append_contacts(contacts);
    contacts_due = false;
  }

  void require_no_contacts_due() const {
    if (contacts_due) throw Failure("the last snapshot's contacts were not written");
  }

  void append_snapshot_state(const StateRecord& s) {
    require_no_contacts_due();
    require_grain_arrays(s);
    use_box(s.box, s.periodic_z);
    if (!snapshots) {
      start_snapshots(s);
    } else {
      use_grain_count(s.position.size());
      if (s.grain_diameter != grain_diameter) {
        throw Failure(
            "grain diameter changed between snapshots; /particles/grains/diameter is "
            "time-independent");
      }
    }
    snapshots->append_state(s);
    contacts_due = true;
  }

  void append_snapshot_state(StateRecord frame, std::size_t n, const GrainArrayFill& fill) {
    require_no_contacts_due();
    if (!snapshots) throw Failure("a snapshot given array by array before the first snapshot");
    use_box(frame.box, frame.periodic_z);
    use_grain_count(n);
    if (frame.grain_diameter != grain_diameter)
      throw Failure("grain diameter changed between snapshots; /particles/grains/diameter is time-independent");
    snapshots->append_state(frame, n, fill);
    contacts_due = true;
  }

  void append_series(const SeriesRow& row) {
    require_no_contacts_due();
    if (!series) series.emplace(file.get());
    series->append(row);
  }

  // A JSON text attribute on `group`, replacing an earlier one of the same name.
  void replace_json_attribute(const std::string& group_path, const char* name, const nlohmann::json& value) {
    const std::string text = value.dump(2);
    const Handle group = make_group(file.get(), group_path);
    const htri_t exists = H5Aexists(group.get(), name);
    if (exists < 0) fail("cannot look up attribute", name);
    if (exists > 0) check(H5Adelete(group.get(), name), "cannot replace attribute", name);
    write_string_attribute(group.get(), name, text);
  }

  // Physics outcome: part of the reproducible content.
  void write_summary(const nlohmann::json& summary) { replace_json_attribute(layout::jammap, "summary", summary); }

  void commit() {
    require_no_contacts_due();
    series.reset();
    snapshots.reset();
    // Written from the in-memory file's own buffer, then closed: no second copy of
    // the file at the run's end (docs/architecture.md, "Speed, fourth round").
    publish_memory_file(path, file.get(), image);
    committed = true;
    if (!file.close()) fail("cannot close the in-memory file of", path);
    // The wall clock beside the run file, never in it: two runs of the same scene,
    // build and thread count are then the same bytes (issue 17). The run file is
    // complete at this point, so a failure here costs only the timing: a warning.
    if (timing) {
      const std::string sidecar = timing_path_for(path);
      try {
        publish(sidecar, timing->dump(1) + "\n");
      } catch (const OutputError& e) {
        std::fprintf(stderr, "jamsim: warning: %s (the run file is complete; only its timing is lost)\n", e.what());
      }
    }
  }
};

RunFileWriter::RunFileWriter(const std::string& path, const std::string& kind) {
  quiet_hdf5();
  if (kind != "packing" && kind != "run") {
    throw InputError(path + ": kind must be \"packing\" or \"run\", got \"" + kind + "\"");
  }
  try {
    impl_ = std::make_unique<Impl>(path, kind);
  } catch (const Failure& e) {
    throw InputError(path + ": " + e.what());
  }
}

// The Impl's members close the file and remove the temporary unless committed.
RunFileWriter::~RunFileWriter() = default;

void RunFileWriter::write_parameters(const nlohmann::json& effective_scene, std::uint64_t seed) {
  impl_->guard([&] { impl_->write_parameters(effective_scene, seed); });
}

void RunFileWriter::write_plates(const StateRecord& state) {
  impl_->guard([&] { impl_->write_plates(state); });
}

void RunFileWriter::append_series(const SeriesRow& row) {
  impl_->guard([&] { impl_->append_series(row); });
}

void RunFileWriter::append_snapshot(const StateRecord& state, const std::vector<ContactRecord>& contacts) {
  impl_->guard([&] { impl_->append_snapshot(state, contacts); });
}

void RunFileWriter::append_snapshot_state(const StateRecord& state) {
  impl_->guard([&] { impl_->append_snapshot_state(state); });
}

void RunFileWriter::append_snapshot_state(StateRecord frame, std::size_t n_grains, const GrainArrayFill& fill) {
  impl_->guard([&] { impl_->append_snapshot_state(std::move(frame), n_grains, fill); });
}

void RunFileWriter::append_snapshot_contacts(const std::vector<ContactRecord>& contacts) {
  impl_->guard([&] { impl_->append_snapshot_contacts(contacts); });
}

void RunFileWriter::write_summary(const nlohmann::json& summary) {
  impl_->guard([&] { impl_->write_summary(summary); });
}

void RunFileWriter::write_timing(const nlohmann::json& timing) {
  impl_->guard([&] { impl_->timing = timing; });
}

std::vector<std::uint8_t> RunFileWriter::flushed_image() {
  std::vector<std::uint8_t> bytes;
  impl_->guard([&] {
    bytes = file_image(impl_->file.get());
  });
  return bytes;
}

void RunFileWriter::commit() {
  impl_->guard([&] { impl_->commit(); });
}

std::string timing_path_for(const std::string& output) {
  const std::string ext = ".h5";
  const bool has_ext = output.size() > ext.size() && output.compare(output.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? output.substr(0, output.size() - ext.size()) : output) + ".timing.json";
}

std::string jammap_version() { return JAMMAP_VERSION; }
std::string jammap_git_revision() { return JAMMAP_GIT_SHA; }

}  // namespace jammap
