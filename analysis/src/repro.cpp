// Structural and bitwise comparison of two HDF5 files. Values are compared in the
// files' own representation (read with the file datatype, so no conversion can
// hide or invent a difference: -0.0 and 0.0 differ, identical NaNs agree).
#include "repro.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>

#include "hdf5_file.h"
#include "input_error.h"

namespace jammap::analysis {
namespace {

using Dims = std::vector<hsize_t>;

// Memory per block read of a large dataset: bounded whatever the run length.
constexpr std::size_t kBlockBytes = std::size_t{8} << 20;

// A difference found: unwinds the walk to the top.
struct Found {
  ContentDifference difference;
};

[[noreturn]] void report(ContentDifference d) { throw Found{std::move(d)}; }

// Which side failed, for the error message.
struct Side {
  std::string file;
  hid_t id;
};

[[noreturn]] void unreadable(const Side& side, const std::string& what) {
  throw InputError(side.file + ": cannot read " + what + " (truncated or corrupt HDF5 file?)");
}

bool excluded_path(const std::string& path, const std::vector<std::string>& excluded) {
  return std::any_of(excluded.begin(), excluded.end(), [&](const std::string& prefix) {
    return path == prefix ||
           (path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0 && path[prefix.size()] == '/');
  });
}

std::string child_path(const std::string& parent, const std::string& name) {
  return parent == "/" ? "/" + name : parent + "/" + name;
}

// ---- describing values for the report --------------------------------------------

std::string describe_type(hid_t type) {
  const std::size_t size = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size) +
             (H5Tget_order(type) == H5T_ORDER_BE ? "be" : "le");
    case H5T_FLOAT:
      return "float" + std::to_string(8 * size) + (H5Tget_order(type) == H5T_ORDER_BE ? "be" : "le");
    case H5T_STRING:
      return H5Tis_variable_str(type) > 0 ? "string(variable)" : "string(" + std::to_string(size) + ")";
    case H5T_COMPOUND:
      return "compound(" + std::to_string(size) + ")";
    case H5T_ARRAY:
      return "array(" + std::to_string(size) + ")";
    case H5T_ENUM:
      return "enum(" + std::to_string(size) + ")";
    case H5T_VLEN:
      return "vlen";
    case H5T_REFERENCE:
      return "reference";
    case H5T_OPAQUE:
      return "opaque(" + std::to_string(size) + ")";
    case H5T_BITFIELD:
      return "bitfield(" + std::to_string(size) + ")";
    default:
      return "unknown(" + std::to_string(size) + ")";
  }
}

nlohmann::json hex_bytes(const unsigned char* bytes, std::size_t size) {
  static const char* digits = "0123456789abcdef";
  std::string text = "0x";
  for (std::size_t i = 0; i < size; ++i) {
    text += digits[bytes[i] >> 4];
    text += digits[bytes[i] & 15];
  }
  return text;
}

// One element in the file's representation, shown as JSON (numbers converted to
// native; non-finite floats as strings, which JSON cannot hold as numbers).
nlohmann::json element_json(hid_t type, const unsigned char* bytes) {
  const std::size_t size = H5Tget_size(type);
  const H5T_class_t type_class = H5Tget_class(type);
  if (type_class == H5T_INTEGER || type_class == H5T_FLOAT) {
    const bool is_float = type_class == H5T_FLOAT;
    const bool is_unsigned = !is_float && H5Tget_sign(type) == H5T_SGN_NONE;
    const hid_t native = is_float ? H5T_NATIVE_DOUBLE : is_unsigned ? H5T_NATIVE_UINT64 : H5T_NATIVE_INT64;
    std::vector<unsigned char> buffer(std::max<std::size_t>(size, 8), 0);
    std::memcpy(buffer.data(), bytes, size);
    if (H5Tconvert(type, native, 1, buffer.data(), nullptr, H5P_DEFAULT) < 0) {
      return hex_bytes(bytes, size);
    }
    if (is_float) {
      double value = 0;
      std::memcpy(&value, buffer.data(), sizeof value);
      if (std::isnan(value)) return "nan";
      if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
      return value;
    }
    if (is_unsigned) {
      std::uint64_t value = 0;
      std::memcpy(&value, buffer.data(), sizeof value);
      return value;
    }
    std::int64_t value = 0;
    std::memcpy(&value, buffer.data(), sizeof value);
    return value;
  }
  if (type_class == H5T_STRING) {
    const char* text = reinterpret_cast<const char*>(bytes);
    return std::string(text, strnlen(text, size));
  }
  return hex_bytes(bytes, size);
}

std::vector<std::uint64_t> unravel(std::uint64_t flat, const Dims& shape) {
  std::vector<std::uint64_t> index(shape.size(), 0);
  for (std::size_t k = shape.size(); k-- > 0;) {
    index[k] = flat % shape[k];
    flat /= shape[k];
  }
  return index;
}

nlohmann::json shape_json(const Dims& shape) { return nlohmann::json(std::vector<hsize_t>(shape)); }

// ---- an array of values: a dataset or an attribute ----------------------------------

// What the walk needs from a dataset or an attribute: its type, shape and a way to
// read a block of leading-axis rows in the file representation.
struct ArrayView {
  h5::Handle type;
  Dims shape;
  // Reads rows [first, first + count) of the leading axis (the whole array if scalar).
  std::function<void(hsize_t first, hsize_t count, void* out)> read_rows;
};

Dims extent_of(hid_t space, const Side& side, const std::string& what) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) unreadable(side, "the shape of " + what);
  Dims shape(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space, shape.data(), nullptr) < 0) {
    unreadable(side, "the shape of " + what);
  }
  return shape;
}

ArrayView dataset_view(hid_t dataset, const Side& side, const std::string& path) {
  ArrayView view;
  view.type = h5::Handle(H5Dget_type(dataset), H5Tclose);
  if (!view.type.valid()) unreadable(side, "the datatype of " + path);
  const h5::Handle space(H5Dget_space(dataset), H5Sclose);
  if (!space.valid()) unreadable(side, "the dataspace of " + path);
  view.shape = extent_of(space.get(), side, path);
  const hid_t type = view.type.get();
  const Dims shape = view.shape;
  view.read_rows = [dataset, type, shape, side, path](hsize_t first, hsize_t count, void* out) {
    herr_t status = 0;
    if (shape.empty()) {
      status = H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
    } else {
      Dims start(shape.size(), 0), block = shape;
      start[0] = first;
      block[0] = count;
      const h5::Handle file_space(H5Dget_space(dataset), H5Sclose);
      const h5::Handle memory_space(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr), H5Sclose);
      status = file_space.valid() && memory_space.valid()
                   ? H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr)
                   : -1;
      if (status >= 0) {
        status = H5Dread(dataset, type, memory_space.get(), file_space.get(), H5P_DEFAULT, out);
      }
    }
    if (status < 0) unreadable(side, "dataset " + path);
  };
  return view;
}

ArrayView attribute_view(hid_t attribute, const Side& side, const std::string& what) {
  ArrayView view;
  view.type = h5::Handle(H5Aget_type(attribute), H5Tclose);
  if (!view.type.valid()) unreadable(side, "the datatype of " + what);
  const h5::Handle space(H5Aget_space(attribute), H5Sclose);
  if (!space.valid()) unreadable(side, "the dataspace of " + what);
  view.shape = extent_of(space.get(), side, what);
  const hid_t type = view.type.get();
  // Attributes are small and read whole, so a block is always the whole array.
  view.read_rows = [attribute, type, side, what](hsize_t, hsize_t, void* out) {
    if (H5Aread(attribute, type, out) < 0) unreadable(side, what);
  };
  return view;
}

std::uint64_t element_count(const Dims& shape) {
  std::uint64_t n = 1;
  for (const hsize_t d : shape) n *= d;
  return n;
}

// Variable-length strings hold pointers, not bytes: compared as text.
void compare_variable_strings(ArrayView& a, ArrayView& b, const ContentDifference& where) {
  const std::uint64_t n = element_count(a.shape);
  std::vector<char*> text_a(n, nullptr), text_b(n, nullptr);
  if (n > 0) {
    a.read_rows(0, a.shape.empty() ? 1 : a.shape[0], text_a.data());
    b.read_rows(0, b.shape.empty() ? 1 : b.shape[0], text_b.data());
  }
  std::optional<ContentDifference> found;
  for (std::uint64_t i = 0; i < n && !found; ++i) {
    const std::string sa = text_a[i] ? text_a[i] : "", sb = text_b[i] ? text_b[i] : "";
    if (sa != sb) {
      found = where;
      found->kind = "value";
      found->index = unravel(i, a.shape);
      found->a = sa;
      found->b = sb;
    }
  }
  for (char* p : text_a) H5free_memory(p);
  for (char* p : text_b) H5free_memory(p);
  if (found) report(*found);
}

void compare_arrays(ArrayView& a, ArrayView& b, const Side& side_a, const Side& side_b, ContentDifference where) {
  if (H5Tequal(a.type.get(), b.type.get()) <= 0) {
    where.kind = "dtype";
    where.a = describe_type(a.type.get());
    where.b = describe_type(b.type.get());
    report(where);
  }
  if (a.shape != b.shape) {
    where.kind = "shape";
    where.a = shape_json(a.shape);
    where.b = shape_json(b.shape);
    report(where);
  }
  const hid_t type = a.type.get();
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {
    compare_variable_strings(a, b, where);
    return;
  }
  if (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tdetect_class(type, H5T_REFERENCE) > 0) {
    throw InputError(side_a.file + ": " + where.path +
                     " has a variable-length or reference datatype, which repro cannot compare");
  }
  (void)side_b;
  const std::size_t element_bytes = H5Tget_size(type);
  const std::uint64_t total = element_count(a.shape);
  if (total == 0) return;
  const std::uint64_t rows = a.shape.empty() ? 1 : a.shape[0];
  const std::uint64_t row_elements = a.shape.empty() ? 1 : total / rows;
  const std::size_t row_bytes = row_elements * element_bytes;
  // Attributes are read whole; datasets in blocks of whole rows.
  const bool whole = a.shape.empty() || where.attribute.size() > 0;
  const std::uint64_t rows_per_block =
      whole ? rows : std::max<std::uint64_t>(1, kBlockBytes / std::max<std::size_t>(row_bytes, 1));
  std::vector<unsigned char> block_a, block_b;
  for (std::uint64_t first = 0; first < rows; first += rows_per_block) {
    const std::uint64_t count = std::min(rows_per_block, rows - first);
    block_a.assign(count * row_bytes, 0);
    block_b.assign(count * row_bytes, 0);
    a.read_rows(first, count, block_a.data());
    b.read_rows(first, count, block_b.data());
    if (std::memcmp(block_a.data(), block_b.data(), block_a.size()) == 0) continue;
    for (std::uint64_t e = 0; e < count * row_elements; ++e) {
      const unsigned char* pa = block_a.data() + e * element_bytes;
      const unsigned char* pb = block_b.data() + e * element_bytes;
      if (std::memcmp(pa, pb, element_bytes) != 0) {
        where.kind = "value";
        where.index = unravel(first * row_elements + e, a.shape);
        where.a = element_json(type, pa);
        where.b = element_json(type, pb);
        report(where);
      }
    }
  }
}

// ---- the walk ------------------------------------------------------------------------

std::vector<std::string> attribute_names(hid_t object, const Side& side, const std::string& path) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t position = 0;
  if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &position, collect, &names) < 0) {
    unreadable(side, "the attributes of " + path);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> link_names(hid_t group, const Side& side, const std::string& path) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t position = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &position, collect, &names) < 0) {
    unreadable(side, "the members of group " + path);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Sorted union, so both files are walked in one order.
std::vector<std::string> merged(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::string> all;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(all));
  return all;
}

bool contains(const std::vector<std::string>& sorted, const std::string& name) {
  return std::binary_search(sorted.begin(), sorted.end(), name);
}

const char* object_type_name(H5O_type_t type) {
  switch (type) {
    case H5O_TYPE_GROUP:
      return "group";
    case H5O_TYPE_DATASET:
      return "dataset";
    case H5O_TYPE_NAMED_DATATYPE:
      return "datatype";
    default:
      return "unknown";
  }
}

class Walk {
 public:
  Walk(Side a, Side b, std::vector<std::string> excluded)
      : a_(std::move(a)), b_(std::move(b)), excluded_(std::move(excluded)) {}

  void object(hid_t oa, hid_t ob, const std::string& path) {
    attributes(oa, ob, path);
    H5O_info_t info_a{}, info_b{};
    if (H5Oget_info2(oa, &info_a, H5O_INFO_BASIC) < 0) unreadable(a_, path);
    if (H5Oget_info2(ob, &info_b, H5O_INFO_BASIC) < 0) unreadable(b_, path);
    if (info_a.type != info_b.type) {
      report({path, "", "object_type", {}, object_type_name(info_a.type), object_type_name(info_b.type)});
    }
    if (info_a.type == H5O_TYPE_DATASET) {
      ArrayView va = dataset_view(oa, a_, path), vb = dataset_view(ob, b_, path);
      compare_arrays(va, vb, a_, b_, {path, "", "", {}, nullptr, nullptr});
    } else if (info_a.type == H5O_TYPE_NAMED_DATATYPE) {
      if (H5Tequal(oa, ob) <= 0) report({path, "", "dtype", {}, describe_type(oa), describe_type(ob)});
    } else if (info_a.type == H5O_TYPE_GROUP) {
      // Hard links may make a group its own ancestor: do not descend into it twice.
      const auto key = std::make_pair(info_a.addr, info_b.addr);
      if (!open_groups_.insert(key).second) return;
      members(oa, ob, path);
      open_groups_.erase(key);
    }
  }

 private:
  void attributes(hid_t oa, hid_t ob, const std::string& path) {
    const auto names_a = attribute_names(oa, a_, path), names_b = attribute_names(ob, b_, path);
    for (const std::string& name : merged(names_a, names_b)) {
      const bool in_a = contains(names_a, name), in_b = contains(names_b, name);
      if (!in_a || !in_b) {
        report({path,
                name,
                "missing",
                {},
                in_a ? nlohmann::json("attribute") : nlohmann::json(nullptr),
                in_b ? nlohmann::json("attribute") : nlohmann::json(nullptr)});
      }
      const h5::Handle aa(H5Aopen(oa, name.c_str(), H5P_DEFAULT), H5Aclose);
      const h5::Handle ab(H5Aopen(ob, name.c_str(), H5P_DEFAULT), H5Aclose);
      const std::string what = path + " attribute " + name;
      if (!aa.valid()) unreadable(a_, what);
      if (!ab.valid()) unreadable(b_, what);
      ArrayView va = attribute_view(aa.get(), a_, what), vb = attribute_view(ab.get(), b_, what);
      compare_arrays(va, vb, a_, b_, {path, name, "", {}, nullptr, nullptr});
    }
  }

  static std::string link_target(hid_t group, const std::string& name, const H5L_info_t& info) {
    std::string value(info.u.val_size, '\0');
    if (H5Lget_val(group, name.c_str(), value.data(), value.size(), H5P_DEFAULT) < 0) return "?";
    return value;
  }

  void members(hid_t ga, hid_t gb, const std::string& path) {
    const auto names_a = link_names(ga, a_, path), names_b = link_names(gb, b_, path);
    for (const std::string& name : merged(names_a, names_b)) {
      const std::string child = child_path(path, name);
      if (excluded_path(child, excluded_)) continue;
      const bool in_a = contains(names_a, name), in_b = contains(names_b, name);
      if (!in_a || !in_b) {
        report({child,
                "",
                "missing",
                {},
                in_a ? nlohmann::json("present") : nlohmann::json(nullptr),
                in_b ? nlohmann::json("present") : nlohmann::json(nullptr)});
      }
      H5L_info_t la{}, lb{};
      if (H5Lget_info(ga, name.c_str(), &la, H5P_DEFAULT) < 0) unreadable(a_, "link " + child);
      if (H5Lget_info(gb, name.c_str(), &lb, H5P_DEFAULT) < 0) unreadable(b_, "link " + child);
      if (la.type != H5L_TYPE_HARD || lb.type != H5L_TYPE_HARD) {
        // Soft and external links are compared by target, never followed.
        const std::string ta = la.type == H5L_TYPE_HARD ? "hard link" : link_target(ga, name, la);
        const std::string tb = lb.type == H5L_TYPE_HARD ? "hard link" : link_target(gb, name, lb);
        if (la.type != lb.type || ta != tb) report({child, "", "link", {}, ta, tb});
        continue;
      }
      const h5::Handle oa(H5Oopen(ga, name.c_str(), H5P_DEFAULT), H5Oclose);
      const h5::Handle ob(H5Oopen(gb, name.c_str(), H5P_DEFAULT), H5Oclose);
      if (!oa.valid()) unreadable(a_, child);
      if (!ob.valid()) unreadable(b_, child);
      object(oa.get(), ob.get(), child);
    }
  }

  Side a_, b_;
  std::vector<std::string> excluded_;
  std::set<std::pair<haddr_t, haddr_t>> open_groups_;
};

}  // namespace

ReproResult compare_physics_content(const std::string& path_a, const std::string& path_b,
                                    const std::vector<std::string>& excluded) {
  const h5::Handle file_a = h5::open_hdf5_file(path_a);
  const h5::Handle file_b = h5::open_hdf5_file(path_b);
  const h5::Handle root_a(H5Gopen2(file_a.get(), "/", H5P_DEFAULT), H5Gclose);
  const h5::Handle root_b(H5Gopen2(file_b.get(), "/", H5P_DEFAULT), H5Gclose);
  if (!root_a.valid()) unreadable({path_a, file_a.get()}, "the root group");
  if (!root_b.valid()) unreadable({path_b, file_b.get()}, "the root group");
  Walk walk({path_a, file_a.get()}, {path_b, file_b.get()}, excluded);
  try {
    walk.object(root_a.get(), root_b.get(), "/");
  } catch (Found& found) {
    return ReproResult{std::move(found.difference)};
  }
  return ReproResult{};
}

nlohmann::json to_json(const ReproResult& result) {
  nlohmann::json out;
  out["identical"] = result.identical();
  if (!result.first_difference) {
    out["first_difference"] = nullptr;
    return out;
  }
  const ContentDifference& d = *result.first_difference;
  nlohmann::json first{{"path", d.path}, {"index", d.index}, {"a", d.a}, {"b", d.b}, {"kind", d.kind}};
  if (!d.attribute.empty()) first["attribute"] = d.attribute;
  out["first_difference"] = first;
  return out;
}

}  // namespace jammap::analysis
