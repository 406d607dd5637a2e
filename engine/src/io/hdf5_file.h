// An HDF5 file opened for reading, and the owning handle of any HDF5 identifier. Public
// because jamana's repro walks two files' HDF5 trees object by object (any HDF5 file,
// not only the run-file layout); everything that knows the layout is in the reader
// (run_file_reader.h), and the write helpers are private (src/hdf5/hdf5_io.h).
#pragma once

#include <hdf5.h>

#include <string>
#include <utility>

namespace jammap::h5 {

// HDF5 would otherwise print its whole error stack to stderr on every failed call,
// including the expected ones (probing a file that is not HDF5).
inline void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      close();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // False if HDF5 reported an error while closing (commit must know).
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(id_);
    id_ = H5I_INVALID_HID;
    return status >= 0;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// Opens `path` read-only, distinguishing the ways a file can be unusable (no such file, a
// directory, not a regular file, not HDF5, truncated): throws an InputError naming the
// file, on one line.
Handle open_hdf5_file(const std::string& path);

}  // namespace jammap::h5
