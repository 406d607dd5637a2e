// HDF5 C API helpers shared by the run-file and checkpoint layers: one-line failures,
// untimed (reproducible) object creation, atomic temporary files, and readers that
// name what is missing. Private to the io target (not on its public include path):
// nothing outside io writes or parses run files.
#pragma once

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hdf5_file.h"
#include "input_error.h"
#include "output_error.h"
#include "superblock.h"

namespace jammap::h5 {

using Dims = std::vector<hsize_t>;

constexpr std::size_t kCompactBytes = 8192;  // H5MD advises compact layout for small data

// A failure described without the file name; the public entry points prefix the
// path and rethrow it as an InputError.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The innermost message on the HDF5 error stack: the most specific cause.
inline std::string hdf5_cause() {
  std::string cause;
  auto innermost = [](unsigned depth, const H5E_error2_t* error, void* out) -> herr_t {
    if (depth == 0 && error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &cause);
  // Low-level I/O failures describe themselves over several lines (time, buffer
  // address, offsets); keep the system's own reason, and always one line.
  const std::string marker = "error message = '";
  if (const auto at = cause.find(marker); at != std::string::npos) {
    const auto end = cause.find('\'', at + marker.size());
    cause = cause.substr(at + marker.size(), end == std::string::npos ? std::string::npos : end - at - marker.size());
  }
  for (char& c : cause)
    if (c == '\n' || c == '\r') c = ' ';
  return cause;
}

[[noreturn]] inline void fail(std::string_view what, std::string_view object) {
  std::string message(what);
  if (!object.empty()) message.append(" ").append(object);
  const std::string cause = hdf5_cause();
  if (!cause.empty()) message.append(" (").append(cause).append(")");
  throw Failure(message);
}

// Messages are built only on failure: appends run 1e6 times in a long run.
inline void check(herr_t status, std::string_view what, std::string_view object = {}) {
  if (status < 0) fail(what, object);
}

inline Handle checked(hid_t id, Handle::Closer closer, std::string_view what, std::string_view object = {}) {
  if (id < 0) fail(what, object);
  return Handle(id, closer);
}

// ---- types -------------------------------------------------------------------

// Files are little-endian whatever the host; memory types are native.
template <typename T>
struct Hdf5Type;
template <>
struct Hdf5Type<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct Hdf5Type<std::int64_t> {
  static hid_t file() { return H5T_STD_I64LE; }
  static hid_t memory() { return H5T_NATIVE_INT64; }
};
template <>
struct Hdf5Type<std::int32_t> {
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t memory() { return H5T_NATIVE_INT32; }
};
template <>
struct Hdf5Type<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t memory() { return H5T_NATIVE_UINT32; }
};
template <>
struct Hdf5Type<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t memory() { return H5T_NATIVE_UINT8; }
};
template <>
struct Hdf5Type<std::uint64_t> {
  static hid_t file() { return H5T_STD_U64LE; }
  static hid_t memory() { return H5T_NATIVE_UINT64; }
};

inline Handle string_type(std::size_t bytes_with_terminator) {
  Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create a string type");
  check(H5Tset_size(type.get(), bytes_with_terminator), "cannot size a string type");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "cannot set string padding");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string encoding");
  return type;
}

// ---- spaces, property lists, groups --------------------------------------------

inline hsize_t element_count(const Dims& shape) {
  hsize_t count = 1;
  for (const hsize_t d : shape) count *= d;
  return count;
}

inline Handle dataspace(const Dims& shape) {
  if (shape.empty()) return checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create a dataspace");
  return checked(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
                 "cannot create a dataspace");
}

inline Handle dataspace(const Dims& shape, const Dims& max_shape) {
  return checked(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), max_shape.data()), H5Sclose,
                 "cannot create a dataspace");
}

// Creation property list with object timestamps off: they would make two runs of
// the same scene differ byte for byte.
inline Handle untimed_creation(hid_t property_class) {
  Handle list = checked(H5Pcreate(property_class), H5Pclose, "cannot create a property list");
  check(H5Pset_obj_track_times(list.get(), 0), "cannot turn off object timestamps");
  return list;
}

inline bool link_exists(hid_t file, const std::string& path) {
  // Walk from the root: H5Lexists fails, rather than answering no, when an
  // intermediate group is missing.
  for (std::size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string prefix = path.substr(0, slash);
    const htri_t exists = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
    if (exists < 0) fail("cannot look up", prefix);
    if (exists == 0) return false;
    if (slash == std::string::npos) return true;
  }
}

// Creates the group and any missing ancestors (all untimed, which HDF5's own
// intermediate-group creation would not be), then opens it.
inline Handle make_group(hid_t file, const std::string& path) {
  const Handle gcpl = untimed_creation(H5P_GROUP_CREATE);
  for (std::size_t slash = path.find('/', 1);; slash = path.find('/', slash + 1)) {
    const std::string prefix = path.substr(0, slash);
    if (!link_exists(file, prefix)) {
      checked(H5Gcreate2(file, prefix.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, "cannot create group",
              prefix);
    }
    if (slash == std::string::npos) break;
  }
  return checked(H5Gopen2(file, path.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group", path);
}

// Returns the path, for use in constructor initialiser lists.
inline std::string created_group(hid_t file, const std::string& path) {
  make_group(file, path);
  return path;
}

inline void hard_link(hid_t file, const std::string& target, const std::string& link) {
  check(H5Lcreate_hard(file, target.c_str(), file, link.c_str(), H5P_DEFAULT, H5P_DEFAULT), "cannot create link", link);
}

// ---- attributes and fixed datasets ---------------------------------------------

template <typename T>
inline void write_attribute(hid_t object, const char* name, const Dims& shape, const T* values) {
  const Handle space = dataspace(shape);
  const Handle attribute = checked(H5Acreate2(object, name, Hdf5Type<T>::file(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                   H5Aclose, "cannot create attribute", name);
  check(H5Awrite(attribute.get(), Hdf5Type<T>::memory(), values), "cannot write attribute", name);
}

// Fixed-length strings, all as wide as the longest plus its terminator.
inline std::string pack_strings(const std::vector<std::string>& texts, std::size_t& width) {
  width = 1;
  for (const auto& text : texts) width = std::max(width, text.size() + 1);
  std::string packed(width * texts.size(), '\0');
  for (std::size_t i = 0; i < texts.size(); ++i) texts[i].copy(&packed[i * width], texts[i].size());
  return packed;
}

inline void write_strings_attribute(hid_t object, const char* name, const std::vector<std::string>& texts,
                                    bool scalar) {
  std::size_t width = 0;
  const std::string packed = pack_strings(texts, width);
  const Handle type = string_type(width);
  const Handle space = scalar ? dataspace({}) : dataspace({texts.size()});
  const Handle attribute = checked(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                                   H5Aclose, "cannot create attribute", name);
  check(H5Awrite(attribute.get(), type.get(), packed.data()), "cannot write attribute", name);
}

inline void write_string_attribute(hid_t object, const char* name, const std::string& text) {
  write_strings_attribute(object, name, {text}, true);
}

inline Handle fixed_layout(std::size_t bytes) {
  Handle dcpl = untimed_creation(H5P_DATASET_CREATE);
  if (bytes > 0 && bytes <= kCompactBytes) {
    check(H5Pset_layout(dcpl.get(), H5D_COMPACT), "cannot set compact layout");
  }
  return dcpl;
}

// A time-independent dataset, written whole; `unit`, if given, as its H5MD unit attribute.
template <typename T>
inline void write_fixed(hid_t file, const std::string& name, const Dims& shape, const T* values,
                        const char* unit = nullptr) {
  const hsize_t count = element_count(shape);
  const Handle dcpl = fixed_layout(count * sizeof(T));
  const Handle space = dataspace(shape);
  const Handle dataset =
      checked(H5Dcreate2(file, name.c_str(), Hdf5Type<T>::file(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
              H5Dclose, "cannot create dataset", name);
  if (unit != nullptr) write_string_attribute(dataset.get(), "unit", unit);
  if (count == 0) return;
  check(H5Dwrite(dataset.get(), Hdf5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values), "cannot write dataset",
        name);
}

inline void write_string_dataset(hid_t file, const std::string& name, const std::string& text,
                                 const char* unit = nullptr) {
  std::size_t width = 0;
  const std::string packed = pack_strings({text}, width);
  const Handle type = string_type(width);
  const Handle dcpl = fixed_layout(width);
  const Handle space = dataspace({});
  const Handle dataset =
      checked(H5Dcreate2(file, name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose,
              "cannot create dataset", name);
  if (unit != nullptr) write_string_attribute(dataset.get(), "unit", unit);
  check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "cannot write dataset",
        name);
}

// `<path>.tmp.<pid>`, removed on destruction unless kept (committed).
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& final_path) : path_(final_path + ".tmp." + std::to_string(::getpid())) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (!kept_) ::unlink(path_.c_str());
  }
  const std::string& path() const { return path_; }
  void keep() { kept_ = true; }

 private:
  std::string path_;
  bool kept_ = false;
};

// The buffer HDF5's core driver keeps a file in, allocated through the file-image
// callbacks (H5Pset_file_image_callbacks) so that it is ours to read: commit writes
// the file out from it (publish_memory_file) instead of first copying it into an image
// as big as the file (docs/architecture.md, "Speed, fourth round"). The driver still
// owns it: it grows it (realloc) and frees it when the file closes.
struct MemoryImage {
  unsigned char* data = nullptr;
  std::size_t size = 0;  // bytes allocated: the driver's end of file
};

inline H5FD_file_image_callbacks_t memory_image_callbacks(MemoryImage* image) {
  H5FD_file_image_callbacks_t cb{};
  cb.image_malloc = [](size_t size, H5FD_file_image_op_t, void* udata) -> void* {
    auto* m = static_cast<MemoryImage*>(udata);
    void* p = std::malloc(size);
    if (p != nullptr) m->data = static_cast<unsigned char*>(p), m->size = size;
    return p;
  };
  cb.image_memcpy = [](void* dest, const void* src, size_t size, H5FD_file_image_op_t, void*) -> void* {
    return std::memcpy(dest, src, size);
  };
  cb.image_realloc = [](void* ptr, size_t size, H5FD_file_image_op_t, void* udata) -> void* {
    auto* m = static_cast<MemoryImage*>(udata);
    void* p = std::realloc(ptr, size);
    if (p != nullptr) m->data = static_cast<unsigned char*>(p), m->size = size;
    return p;
  };
  cb.image_free = [](void* ptr, H5FD_file_image_op_t, void* udata) -> herr_t {
    auto* m = static_cast<MemoryImage*>(udata);
    std::free(ptr);
    if (ptr == m->data) m->data = nullptr, m->size = 0;
    return 0;
  };
  // The property lists HDF5 copies share the one MemoryImage (which outlives the file).
  cb.udata_copy = [](void* udata) -> void* { return udata; };
  cb.udata_free = [](void*) -> herr_t { return 0; };
  cb.udata = image;
  return cb;
}

// A file held in memory (HDF5's core driver, no backing store): every HDF5 call works
// on memory, so a full disk cannot fail inside the library. (It did: a failed
// H5Fclose on a full disk left the file registered, and H5_term_library crashed at
// exit.) The bytes reach the disk only through publish(), whose failures are ours to
// report. Cost: the file's size in memory while it is written (architecture.md).
// With `image`, the driver's buffer is allocated through it (see MemoryImage).
inline Handle create_memory_file(MemoryImage* image = nullptr) {
  const Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create a property list");
  check(H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, /*backing_store=*/0), "cannot select the core driver");
  if (image != nullptr) {
    H5FD_file_image_callbacks_t callbacks = memory_image_callbacks(image);
    check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), "cannot set the file image callbacks");
  }
  // One format version for every object (that of HDF5 1.8, as H5MD advises), so
  // the layout does not depend on which library features happen to be used.
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "cannot set the file format version");
  // Closing the file fails while objects are open: a leaked handle shows up at commit.
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI), "cannot set the close degree");
  const Handle fcpl = untimed_creation(H5P_FILE_CREATE);  // the root group's timestamps
  // The name only labels the image (nothing is created on disk), but HDF5 refuses two
  // open files of one name: the run file and a checkpoint are open at once.
  static std::uint64_t files_made = 0;
  const std::string name = "jammap-memory-file-" + std::to_string(++files_made);
  return checked(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
                 "cannot create an in-memory file");
}

// The bytes of an open file as the disk would hold them.
inline std::vector<std::uint8_t> file_image(hid_t file) {
  // H5Fget_file_image does not update the superblock's end-of-file address; a flush does.
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush the in-memory file");
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size < 0) fail("cannot take the image of the file", {});
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file, bytes.data(), bytes.size()) != size) fail("cannot take the image of the file", {});
  repair_image_superblock(bytes);
  return bytes;
}

// Testing hook: JAMMAP_FAULT_WRITE=TEXT makes publishing any path that contains TEXT
// fail with ENOSPC after half its bytes, as a full disk would: the failure path (one
// line, no half file, the previous checkpoint intact) is then testable without root.
inline bool injected_write_fault(const std::string& path) {
  const char* text = std::getenv("JAMMAP_FAULT_WRITE");
  return text != nullptr && *text != '\0' && path.find(text) != std::string::npos;
}

// Bytes to write, in order.
struct ByteSpan {
  const std::uint8_t* data;
  std::size_t size;
};

// Writes `pieces` one after the other to `path` atomically: `<path>.tmp.<pid>`, fsync,
// rename. On any failure the temporary is removed and `path` is untouched; throws an
// OutputError naming the file and the system's reason (e.g. "No space left on device").
inline void publish(const std::string& path, const std::vector<ByteSpan>& pieces) {
  TemporaryFile temporary(path);
  auto failed = [&](const std::string& doing) {
    const std::string reason = std::strerror(errno);
    throw OutputError(path + ": cannot " + doing + " " + temporary.path() + ": " + reason);
  };
  const int fd = ::open(temporary.path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) failed("create");
  std::size_t size = 0;
  for (const ByteSpan& piece : pieces) size += piece.size;
  const bool fault = injected_write_fault(path);
  std::size_t budget = fault ? size / 2 : size;
  for (const ByteSpan& piece : pieces) {
    const std::size_t limit = std::min(piece.size, budget);
    std::size_t done = 0;
    while (done < limit) {
      const ssize_t n = ::write(fd, piece.data + done, limit - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const int saved = errno;
        ::close(fd);
        errno = saved;
        failed("write");
      }
      done += static_cast<std::size_t>(n);
    }
    budget -= limit;
  }
  if (fault) {
    ::close(fd);
    errno = ENOSPC;
    failed("write");
  }
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    failed("sync");
  }
  if (::close(fd) != 0) failed("close");
  if (std::rename(temporary.path().c_str(), path.c_str()) != 0) failed("rename onto it");
  temporary.keep();
}

inline void publish(const std::string& path, const std::uint8_t* bytes, std::size_t size) {
  publish(path, std::vector<ByteSpan>{{bytes, size}});
}

inline void publish(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  publish(path, bytes.data(), bytes.size());
}

inline void publish(const std::string& path, const std::string& text) {
  publish(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// Publishes an open in-memory file made with `image` as file_image() would give its
// bytes (flushed; the superblock marked closed and its checksum redone), but written
// from the driver's own buffer: only the superblock is copied. A file with an object
// still open (a leaked handle) is refused before anything is written, as closing it
// would fail.
inline void publish_memory_file(const std::string& path, hid_t file, const MemoryImage& image) {
  const ssize_t open_objects = H5Fget_obj_count(
      file, H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR | H5F_OBJ_LOCAL);
  if (open_objects != 0) fail("cannot close the in-memory file of", path);
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush the in-memory file");
  const ssize_t end = H5Fget_file_image(file, nullptr, 0);  // the end of allocated space, as file_image()
  if (end < 0) fail("cannot take the image of the file", {});
  const std::size_t size = static_cast<std::size_t>(end);
  // The driver reads zeros past its end of file; its buffer normally covers the file.
  const std::size_t in_buffer = std::min(size, image.data ? image.size : 0);
  std::vector<std::uint8_t> head(image.data, image.data + std::min<std::size_t>(in_buffer, 64));
  repair_image_superblock(head);
  std::vector<ByteSpan> pieces{{head.data(), head.size()}, {image.data + head.size(), in_buffer - head.size()}};
  const std::vector<std::uint8_t> zeros(size - in_buffer, 0);
  if (!zeros.empty()) pieces.push_back({zeros.data(), zeros.size()});
  publish(path, pieces);
}

inline std::string shape_text(const Dims& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + "]";
}

// An open input file; every lookup failure names the missing object.
class InputFile {
 public:
  // The file as opened by open_hdf5_file (which names the file in its errors).
  explicit InputFile(Handle file) : file_(std::move(file)) {}

  hid_t id() const { return file_.get(); }
  bool has(const std::string& name) const { return link_exists(file_.get(), name); }

  Handle group(const std::string& name) const {
    if (!has(name)) throw Failure("missing group " + name);
    return checked(H5Gopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group", name);
  }

  Handle dataset(const std::string& name) const {
    if (!has(name)) throw Failure("missing dataset " + name);
    return checked(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset", name);
  }

 private:
  Handle file_;
};

inline Dims shape_of(hid_t dataset, const std::string& name) {
  const Handle space = checked(H5Dget_space(dataset), H5Sclose, "no dataspace for", name);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail("cannot read the shape of", name);
  Dims shape(static_cast<std::size_t>(rank));
  if (H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr) < 0) {
    fail("cannot read the shape of", name);
  }
  return shape;
}

inline void expect_shape(const std::string& name, const Dims& actual, const Dims& expected) {
  if (actual != expected) {
    throw Failure(name + " has shape " + shape_text(actual) + ", expected " + shape_text(expected));
  }
}

// A named dataset of known shape, read whole or one row (leading index) at a time.
struct InputDataset {
  InputDataset(const InputFile& in, std::string dataset_name, const Dims& expected)
      : name(std::move(dataset_name)), handle(in.dataset(name)), shape(shape_of(handle.get(), name)) {
    if (!expected.empty()) expect_shape(name, shape, expected);
  }

  template <typename T>
  std::vector<T> all() const {
    std::vector<T> values(element_count(shape));
    if (values.empty()) return values;
    check(H5Dread(handle.get(), Hdf5Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "cannot read",
          name);
    return values;
  }

  template <typename T>
  std::vector<T> row(hsize_t index) const {
    Dims start(shape.size(), 0), count = shape;
    start[0] = index;
    count[0] = 1;
    std::vector<T> values(element_count(count));
    if (values.empty()) return values;
    const Handle file_space = checked(H5Dget_space(handle.get()), H5Sclose, "no dataspace for", name);
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
          "cannot select a row of", name);
    const Handle memory_space = dataspace(count);
    check(
        H5Dread(handle.get(), Hdf5Type<T>::memory(), memory_space.get(), file_space.get(), H5P_DEFAULT, values.data()),
        "cannot read", name);
    return values;
  }

  std::string name;
  Handle handle;
  Dims shape;
};

template <typename T>
T read_scalar_attribute(hid_t object, const std::string& object_name, const char* name) {
  const std::string where = object_name + " attribute " + name;
  const htri_t exists = H5Aexists(object, name);
  if (exists < 0) fail("cannot look up", where);
  if (exists == 0) throw Failure("missing " + where);
  const Handle attribute = checked(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "cannot open", where);
  const Handle space = checked(H5Aget_space(attribute.get()), H5Sclose, "no dataspace for", where);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) throw Failure(where + " is not a scalar");
  T value{};
  check(H5Aread(attribute.get(), Hdf5Type<T>::memory(), &value), "cannot read", where);
  return value;
}

// Fixed-length (as written here) or variable-length (as h5py writes) strings.
inline std::string read_string_attribute(hid_t object, const std::string& object_name, const char* name) {
  const std::string where = object_name + " attribute " + name;
  const htri_t exists = H5Aexists(object, name);
  if (exists < 0) fail("cannot look up", where);
  if (exists == 0) throw Failure("missing " + where);
  const Handle attribute = checked(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "cannot open", where);
  const Handle type = checked(H5Aget_type(attribute.get()), H5Tclose, "no type for", where);
  if (H5Tget_class(type.get()) != H5T_STRING) throw Failure(where + " is not a string");
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) fail("cannot inspect", where);
  if (variable > 0) {
    char* text = nullptr;
    check(H5Aread(attribute.get(), type.get(), &text), "cannot read", where);
    std::string result = text != nullptr ? text : "";
    H5free_memory(text);
    return result;
  }
  std::string buffer(H5Tget_size(type.get()), '\0');
  check(H5Aread(attribute.get(), type.get(), buffer.data()), "cannot read", where);
  buffer.resize(std::strlen(buffer.c_str()));
  return buffer;
}

}  // namespace jammap::h5
