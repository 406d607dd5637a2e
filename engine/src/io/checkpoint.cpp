#include "checkpoint.h"

#include <cstdio>

#include "hdf5_io.h"
#include "input_error.h"

namespace jammap {

namespace {

using namespace h5;

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const Vec3& x : v) out.insert(out.end(), {x.x, x.y, x.z});
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& flat) {
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}

class StateWriter {
 public:
  explicit StateWriter(hid_t file) : file_(file) {}

  void vectors(const std::string& name, const std::vector<Vec3>& v) {
    const auto flat = flatten(v);
    write_fixed<double>(file_, name, {v.size(), 3}, flat.data());
  }
  template <typename T>
  void values(const std::string& name, const std::vector<T>& v) {
    write_fixed<T>(file_, name, {v.size()}, v.data());
  }
  template <typename T>
  void scalar(const std::string& name, T value) {
    write_fixed<T>(file_, name, {}, &value);
  }
  void text(const std::string& name, const std::string& t) { write_string_dataset(file_, name, t); }

 private:
  hid_t file_;
};

class StateReader {
 public:
  explicit StateReader(const InputFile& in) : in_(in) {}
  bool has(const std::string& name) const { return in_.has(name); }

  std::vector<Vec3> vectors(const std::string& name) { return unflatten(InputDataset(in_, name, {}).all<double>()); }
  template <typename T>
  std::vector<T> values(const std::string& name) {
    return InputDataset(in_, name, {}).all<T>();
  }
  template <typename T>
  T scalar(const std::string& name) {
    const auto v = InputDataset(in_, name, {}).all<T>();
    if (v.size() != 1) throw Failure(name + " is not a scalar");
    return v[0];
  }
  std::string text(const std::string& name) {
    const InputDataset d(in_, name, {});
    const Handle type = checked(H5Dget_type(d.handle.get()), H5Tclose, "no type for", name);
    std::string buffer(H5Tget_size(type.get()), '\0');
    check(H5Dread(d.handle.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), "cannot read", name);
    buffer.resize(std::strlen(buffer.c_str()));
    return buffer;
  }

 private:
  const InputFile& in_;
};

void write_pairs(StateWriter& w, const std::string& group, const PairList& list) {
  std::vector<std::uint32_t> i, j;
  std::vector<double> shift;
  for (const Pair& p : list.pairs) {
    i.push_back(p.i);
    j.push_back(p.j);
    shift.insert(shift.end(), {list.shifts.x[p.image_x], list.shifts.y[p.image_y]});
  }
  w.values(group + "/i", i);
  w.values(group + "/j", j);
  w.values(group + "/shift", shift);
  w.vectors(group + "/spring", springs_per_pair(list));  // one per pair, as ever (+0 for those without)
  if (!list.image_z.empty()) {  // a box periodic in z only: its z shifts, as doubles like the others
    std::vector<double> shift_z;
    for (std::uint8_t code : list.image_z) shift_z.push_back(list.shifts.z[code]);
    w.values(group + "/shift_z", shift_z);
  }
}

// The stored shifts are the doubles -k l (k in {-1, 0, 1}), turned back into image codes.
std::uint32_t image_of(double shift, double l, const std::string& group) {
  if (shift == 0) return 0;
  if (shift == -l) return image_code(1);
  if (shift == l) return image_code(-1);
  throw Failure(group + "/shift: expected 0 or +-" + std::to_string(l) + " (a box period), got " + std::to_string(shift));
}

PairList read_pairs(StateReader& r, const std::string& group, const Triple& box) {
  const auto i = r.values<std::uint32_t>(group + "/i");
  const auto j = r.values<std::uint32_t>(group + "/j");
  const auto shift = r.values<double>(group + "/shift");
  if (j.size() != i.size() || shift.size() != 2 * i.size()) throw Failure(group + ": inconsistent pair arrays");
  PairList list;
  list.shifts = ImageShifts(box[0], box[1]);
  for (std::size_t k = 0; k < i.size(); ++k) {
    if (j[k] >= Pair::max_particles) throw Failure(group + "/j: particle id out of range");
    list.pairs.push_back({i[k], j[k], image_of(shift[2 * k], box[0], group), image_of(shift[2 * k + 1], box[1], group)});
  }
  const std::vector<Vec3> spring = r.vectors(group + "/spring");
  if (!spring.empty() && spring.size() != i.size()) throw Failure(group + ": springs do not match pairs");
  set_springs_per_pair(list, spring);
  if (r.has(group + "/shift_z")) {
    const auto shift_z = r.values<double>(group + "/shift_z");
    if (shift_z.size() != i.size()) throw Failure(group + ": z shifts do not match pairs");
    list.shifts = ImageShifts(box[0], box[1], box[2]);
    for (double z : shift_z) list.image_z.push_back(static_cast<std::uint8_t>(image_of(z, box[2], group)));
  }
  return list;
}

constexpr const char* kLists[3] = {"/lists/grain_grain", "/lists/grain_bottom", "/lists/grain_top"};

}  // namespace

std::string checkpoint_path_for(const std::string& output) {
  const std::string ext = ".h5";
  const bool has_ext = output.size() > ext.size() && output.compare(output.size() - ext.size(), ext.size(), ext) == 0;
  return (has_ext ? output.substr(0, output.size() - ext.size()) : output) + ".state.h5";
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
  quiet_hdf5();
  try {
    std::vector<std::uint8_t> bytes;
    {
      Handle file = create_memory_file();
      make_group(file.get(), "/system");
      for (const char* list : kLists) make_group(file.get(), list);
      make_group(file.get(), "/builder");
      make_group(file.get(), "/run");
      StateWriter w(file.get());
      const System& s = c.simulation.system;
      w.values<double>("/system/box", {s.box[0], s.box[1], s.box[2]});
      w.values<double>("/system/diameters", {s.grain_diameter, s.plate_diameter});
      w.scalar<double>("/system/grain_mass", s.grain_mass);
      w.values<std::uint64_t>("/system/counts", {s.n_grains, s.n_bottom, s.n_top});
      if (s.periodic_z) w.scalar<std::int32_t>("/system/periodic_z", 1);
      if (s.n_fixed > 0) w.scalar<std::uint64_t>("/system/fixed_count", s.n_fixed);
      if (s.sized()) {  // sized particles only: a monodisperse checkpoint is as before
        w.values("/system/size", s.size);
        w.values("/system/mass", s.mass);
      }
      w.vectors("/system/position", s.position);
      std::vector<std::int32_t> image;
      for (const auto& im : s.image) image.insert(image.end(), im.begin(), im.end());
      w.values("/system/image", image);
      w.vectors("/system/velocity", s.velocity);
      w.vectors("/system/angular_velocity", s.angular_velocity);
      w.vectors("/system/force", s.force);
      w.vectors("/system/torque", s.torque);
      w.vectors("/system/top_reference", s.top_reference);
      w.values("/system/grain_id", s.grain_id);
      w.scalar<double>("/system/top_mass", s.top.mass);
      w.values<std::int64_t>("/system/top_image", {s.top.motion.image[0], s.top.motion.image[1]});
      w.values<double>("/system/top_motion", {s.top.motion.frac[0], s.top.motion.frac[1], s.top.motion.velocity[0],
                                              s.top.motion.velocity[1], s.top.force[0], s.top.force[1]});
      w.vectors("/system/top_drift", {s.top.drift_since_build});
      const NeighbourLists& l = c.simulation.lists;
      write_pairs(w, kLists[0], l.grain_grain);
      write_pairs(w, kLists[1], l.grain_bottom);
      write_pairs(w, kLists[2], l.grain_top);
      w.vectors("/builder/position_at_build", c.simulation.builder.position_at_build);
      w.scalar<double>("/builder/diameter_at_build", c.simulation.builder.diameter_at_build);
      w.scalar<std::uint64_t>("/builder/builds", c.simulation.builder.builds);
      w.scalar<std::int64_t>("/run/step", c.simulation.step);
      const ArrestWatch& a = c.progress.arrest;
      w.values<double>("/run/arrest_window", {a.started ? 1.0 : 0.0, a.quiet_since, a.low[0], a.low[1], a.high[0], a.high[1]});
      const ArrestWatch& st = c.progress.settle;
      w.values<double>("/run/settle_window", {st.started ? 1.0 : 0.0, st.quiet_since, st.low[0], st.low[1], st.high[0],
                                              st.high[1], c.progress.settle_end, c.progress.settle_arrested ? 1.0 : 0.0});
      w.text("/run/scene", c.scene.dump());
      w.text("/run/origin", c.origin.dump());
      w.values("/run/run_file_image", c.run_file_image);
      // Written last: a reader that finds it knows everything before it is there.
      w.scalar<std::int32_t>("/complete", 1);
      bytes = file_image(file.get());
      if (!file.close()) throw Failure("cannot close the in-memory checkpoint");
    }
    // Temporary, fsync, rename: a failure (a full disk) leaves the previous checkpoint.
    publish(path, bytes);
  } catch (const Failure& e) {
    throw InputError(path + ": " + e.what());
  }
}

namespace {

Checkpoint read_checkpoint_file(const std::string& path) {
  try {
    const InputFile in(open_hdf5_file(path));
    if (!in.has("/complete")) throw Failure("incomplete checkpoint");
    StateReader r(in);
    Checkpoint c;
    System& s = c.simulation.system;
    const auto box = r.values<double>("/system/box");
    const auto diameters = r.values<double>("/system/diameters");
    const auto counts = r.values<std::uint64_t>("/system/counts");
    if (box.size() != 3 || diameters.size() != 2 || counts.size() != 3) throw Failure("malformed /system");
    s.box = {box[0], box[1], box[2]};
    s.grain_diameter = diameters[0];
    s.plate_diameter = diameters[1];
    s.grain_mass = r.scalar<double>("/system/grain_mass");
    s.n_grains = counts[0];
    s.n_bottom = counts[1];
    s.n_top = counts[2];
    s.periodic_z = in.has("/system/periodic_z");
    s.n_fixed = in.has("/system/fixed_count") ? r.scalar<std::uint64_t>("/system/fixed_count") : 0;
    s.position = r.vectors("/system/position");
    const auto image = r.values<std::int32_t>("/system/image");
    for (std::size_t k = 0; k + 2 < image.size(); k += 3) s.image.push_back({image[k], image[k + 1], image[k + 2]});
    s.velocity = r.vectors("/system/velocity");
    s.angular_velocity = r.vectors("/system/angular_velocity");
    s.force = r.vectors("/system/force");
    s.torque = r.vectors("/system/torque");
    s.top_reference = r.vectors("/system/top_reference");
    const std::size_t n = s.n_grains;
    // Memory order of the grains (absent in checkpoints from before reordering: identity).
    if (in.has("/system/grain_id")) {
      s.grain_id = r.values<std::uint32_t>("/system/grain_id");
      std::vector<bool> seen(n, false);
      for (std::uint32_t id : s.grain_id) {
        if (id >= n || seen[id]) throw Failure("/system/grain_id is not a permutation of the grains");
        seen[id] = true;
      }
    } else {
      for (std::size_t k = 0; k < n; ++k) s.grain_id.push_back(static_cast<std::uint32_t>(k));
    }
    if (s.position.size() != s.n_particles() || s.image.size() != n || s.velocity.size() != n ||
        s.angular_velocity.size() != n || s.force.size() != n || s.torque.size() != n ||
        s.top_reference.size() != s.n_top || s.grain_id.size() != n)
      throw Failure("particle arrays do not match /system/counts");
    if (in.has("/system/size")) {
      s.size = r.values<double>("/system/size");
      s.mass = r.values<double>("/system/mass");
      if (s.size.size() != s.n_particles() || s.mass.size() != n) throw Failure("/system/size, /system/mass do not match /system/counts");
      s.update_largest_sizes();
    }
    s.top.mass = r.scalar<double>("/system/top_mass");
    const auto top_image = r.values<std::int64_t>("/system/top_image");
    const auto motion = r.values<double>("/system/top_motion");
    const auto drift = r.vectors("/system/top_drift");
    if (top_image.size() != 2 || motion.size() != 6 || drift.size() != 1) throw Failure("malformed top plate state");
    s.top.motion.image = {top_image[0], top_image[1]};
    s.top.motion.frac = {motion[0], motion[1]};
    s.top.motion.velocity = {motion[2], motion[3]};
    s.top.force = {motion[4], motion[5]};
    s.top.drift_since_build = drift[0];
    c.simulation.lists.grain_grain = read_pairs(r, kLists[0], s.box);
    c.simulation.lists.grain_bottom = read_pairs(r, kLists[1], s.box);
    c.simulation.lists.grain_top = read_pairs(r, kLists[2], s.box);
    c.simulation.builder.position_at_build = r.vectors("/builder/position_at_build");
    c.simulation.builder.diameter_at_build = r.scalar<double>("/builder/diameter_at_build");
    c.simulation.builder.builds = r.scalar<std::uint64_t>("/builder/builds");
    c.simulation.step = r.scalar<std::int64_t>("/run/step");
    // Checkpoints from before the displacement rule have no window: start an empty one
    // (the early stop then waits a full jam_duration from the resume).
    if (in.has("/run/arrest_window")) {
      const std::vector<double> window = r.values<double>("/run/arrest_window");
      if (window.size() != 6) throw Failure("/run/arrest_window: expected 6 values");
      c.progress.arrest.started = window[0] != 0;
      c.progress.arrest.quiet_since = window[1];
      c.progress.arrest.low = {window[2], window[3]};
      c.progress.arrest.high = {window[4], window[5]};
    }
    // Checkpoints from before protocol.settle have none; run_command sets settle_end
    // from the scene when the scene's settle is a fixed time.
    if (in.has("/run/settle_window")) {
      const std::vector<double> window = r.values<double>("/run/settle_window");
      if (window.size() != 8) throw Failure("/run/settle_window: expected 8 values");
      c.progress.settle.started = window[0] != 0;
      c.progress.settle.quiet_since = window[1];
      c.progress.settle.low = {window[2], window[3]};
      c.progress.settle.high = {window[4], window[5]};
      c.progress.settle_end = window[6];
      c.progress.settle_arrested = window[7] != 0;
    }
    c.scene = nlohmann::json::parse(r.text("/run/scene"));
    c.origin = nlohmann::json::parse(r.text("/run/origin"));
    c.run_file_image = r.values<std::uint8_t>("/run/run_file_image");
    return c;
  } catch (const Failure& e) {
    throw InputError(path + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": stored JSON is invalid: " + e.what());
  }
}

}  // namespace

Checkpoint read_checkpoint(const std::string& path) {
  quiet_hdf5();
  try {
    return read_checkpoint_file(path);
  } catch (const InputError& e) {
    // Say that it is the checkpoint, and what to do: the run itself is not lost.
    std::string what = e.what();
    if (what.rfind(path + ": ", 0) == 0) what.erase(0, path.size() + 2);
    if (const auto run_file = what.find(" (expected an HDF5 run file)"); run_file != std::string::npos)
      what.erase(run_file);  // it is a checkpoint, not a run file
    throw InputError(path + ": unusable checkpoint (" + what +
                     "); remove it to start the run afresh, or rerun without --resume");
  }
}

}  // namespace jammap
