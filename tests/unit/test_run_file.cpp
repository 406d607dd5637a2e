// Run and packing files: round trips, atomic publication, byte-for-byte
// reproducibility, the H5MD layout, and one-line errors for bad input.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "build_info.h"
#include "run_file.h"
#include "run_file_reader.h"

namespace fs = std::filesystem;
using namespace jammap;

namespace {

constexpr int kGrains = 5;

// Values that use every mantissa bit, so that bitwise equality means something.
double irregular(int i, int salt) { return std::sin(1.0 + 0.7 * i + 1.3 * salt) * (10.0 + salt); }

Triple irregular_triple(int i, int salt) {
  return {irregular(3 * i, salt), irregular(3 * i + 1, salt), irregular(3 * i + 2, salt)};
}

// Plates are static, so they do not depend on `salt`; everything else does.
StateRecord make_state(int grains, int salt) {
  StateRecord s;
  s.box = {6.5, 5.25, 4.0};
  s.grain_diameter = 1.0;
  s.step = 1000 * salt + 7;
  s.time = irregular(99, salt);
  for (int i = 0; i < grains; ++i) {
    s.position.push_back(irregular_triple(i, salt));
    s.image.push_back({i - salt, 2 * salt, -i});
    s.velocity.push_back(irregular_triple(i + 50, salt));
    s.angular_velocity.push_back(irregular_triple(i + 100, salt));
  }
  for (int i = 0; i < 4; ++i) s.bottom_plate.push_back(irregular_triple(i + 200, 0));
  for (int i = 0; i < 3; ++i) s.top_plate_reference.push_back(irregular_triple(i + 300, 0));
  s.top_mass = 7.25;
  s.top.image = {salt, -3 * salt};
  s.top.frac = {irregular(400, salt), irregular(401, salt)};
  s.top.velocity = {irregular(402, salt), irregular(403, salt)};
  return s;
}

std::vector<ContactRecord> make_contacts(int count, int salt) {
  std::vector<ContactRecord> contacts;
  for (int i = 0; i < count; ++i) {
    contacts.push_back({{i, i + 1 + salt}, irregular_triple(i, salt + 10), irregular_triple(i, salt + 20)});
  }
  return contacts;
}

SeriesRow make_row(int k) {
  SeriesRow r;
  r.step = 10 * k;
  r.time = 0.01 * k;
  r.plate_position = {irregular(k, 1), irregular(k, 2)};
  r.plate_velocity = {irregular(k, 3), irregular(k, 4)};
  r.applied_stress = {irregular(k, 5), irregular(k, 6)};
  r.top_wall_stress = {irregular(k, 7), irregular(k, 8)};
  r.bottom_wall_stress = {irregular(k, 9), irregular(k, 10)};
  r.kinetic_energy = irregular(k, 11);
  r.elastic_energy = irregular(k, 12);
  r.mean_contact_number = irregular(k, 13);
  for (int i = 0; i < 9; ++i) r.stress[i] = irregular(9 * k + i, 14);
  return r;
}

nlohmann::json make_scene() {
  return nlohmann::json::parse(R"({"system": {"box": [6.5, 5.25, 4.0], "phi": 0.6, "seed": 3},
                                  "contact": {"mu": 0.8, "k_n": 200000.0}, "fidelity": "draft"})");
}

// A packing with plates, two snapshots with 3 and then 7 contacts, and series rows.
void write_packing(const std::string& path, std::uint64_t seed = 12345) {
  RunFileWriter writer(path, "packing");
  writer.write_parameters(make_scene(), seed);
  const StateRecord first = make_state(kGrains, 1);
  writer.write_plates(first);
  for (int k = 0; k < 3; ++k) writer.append_series(make_row(k));
  writer.append_snapshot(first, make_contacts(3, 1));
  for (int k = 3; k < 5; ++k) writer.append_series(make_row(k));
  writer.append_snapshot(make_state(kGrains, 2), make_contacts(7, 2));
  writer.commit();
}

template <typename T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <typename T>
void expect_same_bits(const std::vector<T>& actual, const std::vector<T>& expected, const char* what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i)
    EXPECT_TRUE(same_bits(actual[i], expected[i])) << what << "[" << i << "]";
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> directory_listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Direct HDF5 access for checking the layout independently of the reader under test.
template <typename T>
std::vector<T> read_dataset(const std::string& path, const std::string& name, hid_t memory_type,
                            std::vector<hsize_t>* shape = nullptr) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(dataset);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hsize_t count = 1;
  for (const hsize_t d : dims) count *= d;
  std::vector<T> values(dataset >= 0 ? count : 0);
  if (!values.empty()) H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  if (shape != nullptr) *shape = dims;
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(file);
  return values;
}

std::string read_string_attribute(const std::string& path, const std::string& object, const char* name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t attribute = H5Aopen_by_name(file, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  std::string text(attribute >= 0 ? H5Tget_size(type) : 0, '\0');
  if (!text.empty()) H5Aread(attribute, type, text.data());
  H5Tclose(type);
  H5Aclose(attribute);
  H5Fclose(file);
  return text.c_str();
}

class RunFileTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("jammap_run_file_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The reader must fail with one line that names the file.
  static void expect_one_line_error(const std::function<void()>& read, const std::string& file,
                                    const std::string& expected_part) {
    try {
      read();
      ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file), std::string::npos) << message;
      EXPECT_NE(message.find(expected_part), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }

  fs::path dir_;
};

TEST_F(RunFileTest, FinalStateIsTheLastSnapshotBitwise) {
  const std::string file = path("packing.h5");
  write_packing(file);
  const StateRecord expected = make_state(kGrains, 2);
  const StateRecord actual = RunFileReader(file).final_state();

  EXPECT_TRUE(same_bits(actual.box, expected.box));
  EXPECT_TRUE(same_bits(actual.grain_diameter, expected.grain_diameter));
  EXPECT_EQ(actual.step, expected.step);
  EXPECT_TRUE(same_bits(actual.time, expected.time));
  expect_same_bits(actual.position, expected.position, "position");
  expect_same_bits(actual.image, expected.image, "image");
  expect_same_bits(actual.velocity, expected.velocity, "velocity");
  expect_same_bits(actual.angular_velocity, expected.angular_velocity, "angular_velocity");
  expect_same_bits(actual.bottom_plate, expected.bottom_plate, "bottom_plate");
  expect_same_bits(actual.top_plate_reference, expected.top_plate_reference, "top_plate_reference");
  EXPECT_TRUE(same_bits(actual.top_mass, expected.top_mass));
  EXPECT_EQ(actual.top.image, expected.top.image);
  EXPECT_TRUE(same_bits(actual.top.frac, expected.top.frac));
  EXPECT_TRUE(same_bits(actual.top.velocity, expected.top.velocity));
}

TEST_F(RunFileTest, EffectiveSceneRoundTrips) {
  const std::string file = path("packing.h5");
  write_packing(file);
  EXPECT_EQ(RunFileReader(file).effective_scene(), make_scene());
  // Stored as nlohmann's 2-space dump (sorted keys), in the attribute and the dataset alike.
  EXPECT_EQ(read_string_attribute(file, "/parameters", "scene"), make_scene().dump(2));
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::uint64_t seed = 0;
  const hid_t attribute = H5Aopen_by_name(h5, "/parameters", "seed", H5P_DEFAULT, H5P_DEFAULT);
  H5Aread(attribute, H5T_NATIVE_UINT64, &seed);
  H5Aclose(attribute);
  H5Fclose(h5);
  EXPECT_EQ(seed, 12345u);
}

TEST_F(RunFileTest, LargeSceneRoundTrips) {
  // Beyond the 64 KiB that fit in an object header: HDF5 must move it to dense storage.
  nlohmann::json scene;
  for (int i = 0; i < 4000; ++i) scene["key" + std::to_string(i)] = std::string(20, 'x');
  const std::string file = path("large.h5");
  RunFileWriter writer(file, "run");
  writer.write_parameters(scene, 1);
  writer.commit();
  EXPECT_EQ(RunFileReader(file).effective_scene(), scene);
}

TEST_F(RunFileTest, CommitPublishesOnlyTheFinalFile) {
  const std::string file = path("run.h5");
  const std::string temporary = file + ".tmp." + std::to_string(::getpid());
  {
    RunFileWriter writer(file, "run");
    writer.append_series(make_row(0));
    // The file is built in memory: nothing is on disk before commit (a kill leaves nothing).
    EXPECT_FALSE(fs::exists(file));
    EXPECT_FALSE(fs::exists(temporary));
    EXPECT_TRUE(directory_listing(dir_).empty());
    writer.commit();
  }
  EXPECT_EQ(directory_listing(dir_), std::vector<std::string>{"run.h5"});
}

TEST_F(RunFileTest, WriterDestroyedWithoutCommitLeavesNoFile) {
  const std::string file = path("abandoned.h5");
  {
    RunFileWriter writer(file, "run");
    writer.write_parameters(make_scene(), 1);
    writer.append_snapshot(make_state(kGrains, 1), make_contacts(2, 1));
  }
  EXPECT_TRUE(directory_listing(dir_).empty());
}

TEST_F(RunFileTest, IdenticalCallsGiveIdenticalBytes) {
  write_packing(path("a.h5"));
  // Past a second boundary, so any object timestamp left on would show.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_packing(path("b.h5"));
  write_packing(path("other_seed.h5"), 54321);
  const std::string a = file_bytes(path("a.h5"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == file_bytes(path("b.h5")));
  EXPECT_FALSE(a == file_bytes(path("other_seed.h5")));  // the comparison can tell files apart
}

TEST_F(RunFileTest, H5mdHeaderIsInPlace) {
  const std::string file = path("packing.h5");
  write_packing(file);
  EXPECT_EQ(read_string_attribute(file, "/h5md/author", "name"), "jammap");
  EXPECT_EQ(read_string_attribute(file, "/h5md/creator", "name"), "jammap");
  EXPECT_EQ(read_string_attribute(file, "/h5md/creator", "version"),
            std::string(JAMMAP_VERSION) + " (" + JAMMAP_GIT_SHA + ")");
  EXPECT_EQ(read_string_attribute(file, "/jammap", "kind"), "packing");

  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  int version[2] = {0, 0};
  const hid_t attribute = H5Aopen_by_name(h5, "/h5md", "version", H5P_DEFAULT, H5P_DEFAULT);
  H5Aread(attribute, H5T_NATIVE_INT, version);
  H5Aclose(attribute);
  H5Fclose(h5);
  EXPECT_EQ(version[0], 1);
  EXPECT_EQ(version[1], 1);
}

// Every dataset carries an H5MD unit attribute, in the reduced units docs/scene.md
// names (D, m, tau and their products; "1" for pure numbers, counts and indices).
TEST_F(RunFileTest, EveryDatasetHasAUnit) {
  const std::string file = path("packing.h5");
  write_packing(file);
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  std::map<std::string, std::string> units;  // dataset -> unit ("" if none)
  auto visit = [](hid_t object, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    std::string unit;
    if (H5Aexists_by_name(object, name, "unit", H5P_DEFAULT) > 0) {
      const hid_t attribute = H5Aopen_by_name(object, name, "unit", H5P_DEFAULT, H5P_DEFAULT);
      const hid_t type = H5Aget_type(attribute);
      std::string buffer(H5Tget_size(type), '\0');
      H5Aread(attribute, type, buffer.data());
      unit = buffer.c_str();
      H5Tclose(type);
      H5Aclose(attribute);
    }
    (*static_cast<std::map<std::string, std::string>*>(data))[std::string("/") + name] = unit;
    return 0;
  };
  H5Ovisit(h5, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &units);
  H5Fclose(h5);
  ASSERT_GT(units.size(), 30u);
  const std::set<std::string> allowed = {"1",           "D",          "m",       "tau", "D/tau", "1/tau",
                                         "m/(D tau^2)", "m D^2/tau^2", "m D/tau^2", "none (JSON text)"};
  for (const auto& [dataset, unit] : units) {
    EXPECT_FALSE(unit.empty()) << dataset << " has no unit attribute";
    EXPECT_TRUE(allowed.count(unit)) << dataset << ": unit '" << unit << "' is not one of docs/scene.md's";
  }
  EXPECT_EQ(units["/particles/grains/position/value"], "D");
  EXPECT_EQ(units["/particles/grains/position/time"], "tau");
  EXPECT_EQ(units["/particles/grains/position/step"], "1");
  EXPECT_EQ(units["/particles/grains/angular_velocity/value"], "1/tau");
  EXPECT_EQ(units["/observables/stress/value"], "m/(D tau^2)");
  EXPECT_EQ(units["/observables/kinetic_energy/value"], "m D^2/tau^2");
  EXPECT_EQ(units["/observables/contacts/normal_force/value"], "m D/tau^2");
  EXPECT_EQ(units["/particles/grains/mass"], "m");
}

TEST_F(RunFileTest, ContactsArePaddedToTheWidestSnapshot) {
  const std::string file = path("packing.h5");
  write_packing(file);
  std::vector<hsize_t> shape;
  const auto pairs = read_dataset<std::int64_t>(file, "/connectivity/contacts/value", H5T_NATIVE_INT64, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{2, 7, 2}));
  const auto first = make_contacts(3, 1), second = make_contacts(7, 2);
  for (int i = 0; i < 7; ++i) {
    const std::int64_t* row0 = &pairs[2 * i];
    const std::int64_t* row1 = &pairs[2 * (7 + i)];
    EXPECT_EQ(row0[0], i < 3 ? first[i].pair[0] : -1) << i;
    EXPECT_EQ(row0[1], i < 3 ? first[i].pair[1] : -1) << i;
    EXPECT_EQ(row1[0], second[i].pair[0]) << i;
    EXPECT_EQ(row1[1], second[i].pair[1]) << i;
  }
  const auto normal = read_dataset<double>(file, "/observables/contacts/normal_force/value", H5T_NATIVE_DOUBLE, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{2, 7, 3}));
  EXPECT_TRUE(same_bits(normal[3 * 2 + 1], first[2].normal_force[1]));
  EXPECT_TRUE(std::isnan(normal[3 * 3]));  // padding of the first snapshot
  const auto tangential = read_dataset<double>(file, "/observables/contacts/tangential_force/value", H5T_NATIVE_DOUBLE);
  EXPECT_TRUE(same_bits(tangential[3 * (7 + 6) + 2], second[6].tangential_force[2]));
  EXPECT_EQ(read_dataset<std::int64_t>(file, "/observables/contacts/count/value", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{3, 7}));
  EXPECT_EQ(read_dataset<std::int64_t>(file, "/connectivity/contacts/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{1007, 2007}));
}

TEST_F(RunFileTest, PlateIdsFollowTheGrains) {
  const std::string file = path("packing.h5");
  write_packing(file);
  EXPECT_EQ(read_dataset<std::int64_t>(file, "/particles/grains/id", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(read_dataset<std::int64_t>(file, "/particles/bottom_plate/id", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{5, 6, 7, 8}));
  EXPECT_EQ(read_dataset<std::int64_t>(file, "/particles/top_plate/id", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{9, 10, 11}));
  EXPECT_EQ(read_dataset<double>(file, "/particles/grains/mass", H5T_NATIVE_DOUBLE), std::vector<double>(kGrains, 1.0));
  EXPECT_EQ(read_dataset<double>(file, "/particles/top_plate/box/edges", H5T_NATIVE_DOUBLE),
            (std::vector<double>{6.5, 5.25, 4.0}));
}

TEST_F(RunFileTest, SeriesSpansSeveralChunks) {
  const std::string file = path("series.h5");
  constexpr int kRows = 2500;  // more than two chunks of 1024 rows
  {
    RunFileWriter writer(file, "run");
    for (int k = 0; k < kRows; ++k) writer.append_series(make_row(k));
    writer.commit();
  }
  std::vector<hsize_t> shape;
  const auto stress = read_dataset<double>(file, "/observables/stress/value", H5T_NATIVE_DOUBLE, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{kRows, 3, 3}));
  const auto applied = read_dataset<double>(file, "/observables/applied_stress/value", H5T_NATIVE_DOUBLE, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{kRows, 2}));
  const auto energy = read_dataset<double>(file, "/observables/mean_contact_number/value", H5T_NATIVE_DOUBLE, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{kRows}));
  for (const int k : {0, 1023, 1024, 2049, kRows - 1}) {
    const SeriesRow row = make_row(k);
    EXPECT_TRUE(same_bits(stress[9 * k + 5], row.stress[5])) << k;
    EXPECT_TRUE(same_bits(applied[2 * k + 1], row.applied_stress[1])) << k;
    EXPECT_TRUE(same_bits(energy[k], row.mean_contact_number)) << k;
  }
  // The elements share one clock (hard links), so every element sees the same steps.
  const auto steps = read_dataset<std::int64_t>(file, "/observables/plate_velocity/step", H5T_NATIVE_INT64);
  ASSERT_EQ(steps.size(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(steps[kRows - 1], make_row(kRows - 1).step);
  EXPECT_EQ(steps, read_dataset<std::int64_t>(file, "/observables/kinetic_energy/step", H5T_NATIVE_INT64));
}

TEST_F(RunFileTest, FileWithoutPlatesReadsWithoutPlates) {
  const std::string file = path("bare.h5");
  StateRecord state = make_state(kGrains, 3);
  state.bottom_plate.clear();
  state.top_plate_reference.clear();
  {
    RunFileWriter writer(file, "run");
    writer.append_snapshot(state, {});
    writer.commit();
  }
  const StateRecord actual = RunFileReader(file).final_state();
  expect_same_bits(actual.position, state.position, "position");
  EXPECT_TRUE(actual.bottom_plate.empty());
  EXPECT_TRUE(actual.top_plate_reference.empty());
  EXPECT_EQ(actual.top.image, (std::array<std::int64_t, 2>{0, 0}));
  std::vector<hsize_t> shape;
  read_dataset<std::int64_t>(file, "/connectivity/contacts/value", H5T_NATIVE_INT64, &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{1, 0, 2}));
}

// The wall clock goes beside the file (RUN.timing.json), never into it: the file's
// bytes do not depend on it.
TEST_F(RunFileTest, TimingIsASidecarReplacedByTheLastCall) {
  const std::string file = path("run.h5"), other = path("other.h5");
  for (const auto& [name, seconds] : {std::pair{file, 2.5}, std::pair{other, 7.25}}) {
    RunFileWriter writer(name, "run");
    writer.write_timing({{"wall_seconds", 1.5}});
    writer.write_timing({{"wall_seconds", seconds}});
    writer.commit();
  }
  EXPECT_EQ(timing_path_for(file), path("run.timing.json"));
  std::ifstream in(timing_path_for(file));
  EXPECT_EQ(nlohmann::json::parse(in), (nlohmann::json{{"wall_seconds", 2.5}}));
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  EXPECT_EQ(H5Lexists(h5, "/jammap/timing", H5P_DEFAULT), 0);
  H5Fclose(h5);
  std::ifstream a(file, std::ios::binary), b(other, std::ios::binary);
  const std::string bytes_a((std::istreambuf_iterator<char>(a)), {}), bytes_b((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(bytes_a, bytes_b);  // different timing, same bytes
}

// Rows wider than one chunk (1024 contacts) are written a chunk at a time; in two
// calls (state, then contacts) a snapshot gives the bytes of one call.
TEST_F(RunFileTest, ContactRowsOfSeveralChunksAndSplitSnapshots) {
  const auto first = make_contacts(1500, 1), second = make_contacts(2600, 2);
  auto write = [&](const std::string& file, bool split) {
    RunFileWriter writer(file, "run");
    writer.write_parameters(make_scene(), 7);
    if (split) {
      writer.append_snapshot_state(make_state(kGrains, 1));
      writer.append_snapshot_contacts(first);
    } else {
      writer.append_snapshot(make_state(kGrains, 1), first);
    }
    writer.append_snapshot(make_state(kGrains, 2), second);
    writer.commit();
  };
  write(path("whole.h5"), false);
  write(path("split.h5"), true);
  EXPECT_TRUE(file_bytes(path("whole.h5")) == file_bytes(path("split.h5")));
  std::vector<hsize_t> shape;
  const auto pairs = read_dataset<std::int64_t>(path("split.h5"), "/connectivity/contacts/value", H5T_NATIVE_INT64, &shape);
  ASSERT_EQ(shape, (std::vector<hsize_t>{2, 2600, 2}));
  for (int i : {0, 1023, 1024, 1499, 1500, 2047, 2048, 2599}) {
    EXPECT_EQ(pairs[2 * i + 1], i < 1500 ? first[i].pair[1] : -1) << i;
    EXPECT_EQ(pairs[2 * (2600 + i) + 1], second[i].pair[1]) << i;
  }
  const auto normal = read_dataset<double>(path("split.h5"), "/observables/contacts/normal_force/value", H5T_NATIVE_DOUBLE);
  EXPECT_TRUE(same_bits(normal[3 * (2600 + 2599) + 2], second[2599].normal_force[2]));
  EXPECT_TRUE(same_bits(normal[3 * 1024], first[1024].normal_force[0]));
}

// A snapshot after the first, given array by array (the run's way: no whole record
// beside the grains' arrays), is the same file as one given its whole record.
TEST_F(RunFileTest, SnapshotArrayByArrayIsTheRecordsFile) {
  const StateRecord first = make_state(kGrains, 1), second = make_state(kGrains, 2);
  const std::vector<ContactRecord> contacts = make_contacts(9, 2);
  auto write = [&](const std::string& file, bool by_array) {
    RunFileWriter writer(file, "run");
    writer.write_parameters(make_scene(), 7);
    writer.append_snapshot(first, make_contacts(3, 1));
    writer.append_series(make_row(1));
    if (by_array) {
      StateRecord frame;  // the header only, as System::frame_header gives it
      frame.box = second.box;
      frame.grain_diameter = second.grain_diameter;
      frame.step = second.step;
      frame.time = second.time;
      frame.top = second.top;
      std::vector<GrainArray> asked;
      writer.append_snapshot_state(frame, kGrains, [&](GrainArray array, StateRecord& r) {
        // Each array alone: the writer has released the one before.
        EXPECT_TRUE(r.position.empty() && r.image.empty() && r.velocity.empty() && r.angular_velocity.empty());
        asked.push_back(array);
        if (array == GrainArray::position) r.position = second.position;
        if (array == GrainArray::image) r.image = second.image;
        if (array == GrainArray::velocity) r.velocity = second.velocity;
        if (array == GrainArray::angular_velocity) r.angular_velocity = second.angular_velocity;
      });
      EXPECT_EQ(asked, std::vector<GrainArray>(std::begin(kGrainArrays), std::end(kGrainArrays)));
      writer.append_snapshot_contacts(contacts);
    } else {
      writer.append_snapshot(second, contacts);
    }
    writer.commit();
  };
  write(path("record.h5"), false);
  write(path("arrays.h5"), true);
  EXPECT_TRUE(file_bytes(path("record.h5")) == file_bytes(path("arrays.h5")));
  const RunHistory history = RunFileReader(path("arrays.h5")).history();
  ASSERT_EQ(history.snapshots.size(), 2u);
  EXPECT_EQ(history.snapshots[1].step, second.step);
  for (int i = 0; i < kGrains; ++i) {
    EXPECT_TRUE(same_bits(history.snapshots[1].position[i][1], second.position[i][1])) << i;
    EXPECT_EQ(history.snapshots[1].image[i], second.image[i]) << i;
    EXPECT_TRUE(same_bits(history.snapshots[1].angular_velocity[i][2], second.angular_velocity[i][2])) << i;
  }
}

TEST_F(RunFileTest, SnapshotArrayByArrayMisuseFails) {
  auto fill_from = [](const StateRecord& s) {
    return [&s](GrainArray array, StateRecord& r) {
      if (array == GrainArray::position) r.position = s.position;
      if (array == GrainArray::image) r.image = s.image;
      if (array == GrainArray::velocity) r.velocity = s.velocity;
      if (array == GrainArray::angular_velocity) r.angular_velocity = s.angular_velocity;
    };
  };
  const StateRecord state = make_state(kGrains, 1), shorter = make_state(kGrains - 1, 2);
  {
    RunFileWriter writer(path("first.h5"), "run");  // the first snapshot fixes ids, masses, diameters
    EXPECT_THROW(writer.append_snapshot_state(state, kGrains, fill_from(state)), InputError);
  }
  {
    RunFileWriter writer(path("count.h5"), "run");
    writer.append_snapshot(state, {});
    EXPECT_THROW(writer.append_snapshot_state(shorter, kGrains - 1, fill_from(shorter)), InputError);
  }
  {
    RunFileWriter writer(path("short.h5"), "run");
    writer.append_snapshot(state, {});
    try {
      writer.append_snapshot_state(state, kGrains, fill_from(shorter));  // arrays of 4 for 5 grains
      ADD_FAILURE() << "an array of the wrong length was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("position"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(directory_listing(dir_).empty());
}

TEST_F(RunFileTest, SplitSnapshotMisuseFails) {
  RunFileWriter writer(path("split_misuse.h5"), "run");
  EXPECT_THROW(writer.append_snapshot_contacts({}), InputError);  // no state before
  RunFileWriter other(path("split_misuse2.h5"), "run");
  other.append_snapshot_state(make_state(kGrains, 1));
  EXPECT_THROW(other.commit(), InputError);  // its contacts were never written
  EXPECT_FALSE(fs::exists(path("split_misuse2.h5")));
}

TEST_F(RunFileTest, MisuseFailsAndNothingIsPublished) {
  const std::string file = path("misuse.h5");
  {
    RunFileWriter writer(file, "run");
    writer.append_snapshot(make_state(kGrains, 1), {});
    EXPECT_THROW(writer.append_snapshot(make_state(kGrains + 1, 2), {}), InputError);
    // After a failure the writer refuses to go on, so the file cannot be committed.
    EXPECT_THROW(writer.commit(), InputError);
  }
  EXPECT_TRUE(directory_listing(dir_).empty());

  RunFileWriter writer(file, "run");
  writer.append_snapshot(make_state(kGrains, 1), {});
  try {
    writer.write_plates(make_state(kGrains, 1));
    ADD_FAILURE() << "write_plates after a snapshot was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  EXPECT_THROW({ RunFileWriter unknown_kind(path("x.h5"), "checkpoint"); }, InputError);
}

TEST_F(RunFileTest, NonHdf5FileIsRejected) {
  const std::string file = path("not.h5");
  std::ofstream(file) << "this is not HDF5\n";
  expect_one_line_error([&] { RunFileReader(file).final_state(); }, file, "not an HDF5 file");
  expect_one_line_error([&] { RunFileReader(file).effective_scene(); }, file, "not an HDF5 file");
}

TEST_F(RunFileTest, MissingFileIsRejected) {
  const std::string file = path("missing.h5");
  expect_one_line_error([&] { RunFileReader(file).final_state(); }, file, "no such file");
  expect_one_line_error([&] { RunFileReader(file).effective_scene(); }, file, "no such file");
}

// A damaged object header (here: /parameters' signature overwritten) is said as such, on
// one line naming the file, without the HDF5 library's internals (issue 19, Messages).
TEST_F(RunFileTest, DamagedFileIsSaidPlainly) {
  const std::string file = path("damaged.h5");
  write_packing(file);
  haddr_t address = 0;
  {
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5O_info_t info;
    ASSERT_GE(H5Oget_info_by_name1(h5, "/parameters", &info, H5P_DEFAULT), 0);
    address = info.addr;
    H5Fclose(h5);
  }
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(address));
    f.write("XXXX", 4);
  }
  try {
    RunFileReader(file).effective_scene();
    ADD_FAILURE() << "a damaged file was read";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find("the file is damaged or cut short"), std::string::npos) << message;
    EXPECT_EQ(message.find("signature"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST_F(RunFileTest, FileLackingADatasetIsRejected) {
  const std::string file = path("packing.h5");
  write_packing(file);
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Ldelete(h5, "/particles/grains/velocity/value", H5P_DEFAULT), 0);
  H5Fclose(h5);
  expect_one_line_error([&] { RunFileReader(file).final_state(); }, file, "missing dataset /particles/grains/velocity/value");

  const std::string series_only = path("series_only.h5");
  {
    RunFileWriter writer(series_only, "run");
    writer.append_series(make_row(0));
    writer.commit();
  }
  expect_one_line_error([&] { RunFileReader(series_only).final_state(); }, series_only,
                        "missing dataset /particles/grains/position/value");
  expect_one_line_error([&] { RunFileReader(series_only).effective_scene(); }, series_only, "missing group /parameters");
}

TEST_F(RunFileTest, FileWithoutSnapshotIsRejected) {
  // A grains position element with no rows, as an interrupted writer might leave it.
  const std::string file = path("empty.h5");
  const hid_t h5 = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  const hsize_t dims[3] = {0, 4, 3}, max_dims[3] = {H5S_UNLIMITED, 4, 3}, chunk[3] = {1, 4, 3};
  const hid_t space = H5Screate_simple(3, dims, max_dims);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 3, chunk);
  const hid_t dataset =
      H5Dcreate2(h5, "/particles/grains/position/value", H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
  ASSERT_GE(dataset, 0);
  H5Dclose(dataset);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Pclose(lcpl);
  H5Fclose(h5);
  expect_one_line_error([&] { RunFileReader(file).final_state(); }, file, "no snapshot");
}

TEST_F(RunFileTest, TruncatedFileIsRejected) {
  const std::string whole = path("packing.h5");
  write_packing(whole);
  const std::string bytes = file_bytes(whole);
  const std::string file = path("truncated.h5");
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  expect_one_line_error([&] { RunFileReader(file).final_state(); }, file, "truncated");
  expect_one_line_error([&] { RunFileReader(file).effective_scene(); }, file, "truncated");
}

TEST(RunFileVersion, ComesFromTheBuild) {
  EXPECT_EQ(jammap_version(), JAMMAP_VERSION);
  EXPECT_EQ(jammap_git_revision(), JAMMAP_GIT_SHA);
  EXPECT_FALSE(jammap_version().empty());
}

}  // namespace
