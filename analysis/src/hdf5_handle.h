// RAII ownership of HDF5 identifiers for the analysis readers, and the one-line
// error type every bad input becomes. The engine's equivalent is private to
// run_file.cpp, so the analysis keeps its own small copy of the idea.
#pragma once

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace jammap::analysis {

// Unusable input (not HDF5, missing dataset, truncated, wrong shape): the message
// names the file and what was expected; jamana prints it on one line and exits 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class H5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Handle() = default;
  H5Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  H5Handle(H5Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  H5Handle& operator=(H5Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  ~H5Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  void reset() {
    if (id_ >= 0 && closer_ != nullptr) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// HDF5 prints its whole error stack on every failed call unless told not to;
// failures here are reported by InputError instead.
inline void silence_hdf5_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// Opens `path` read-only, distinguishing the ways a file can be unusable.
H5Handle open_hdf5_file(const std::string& path);

}  // namespace jammap::analysis
