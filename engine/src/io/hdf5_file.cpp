#include "hdf5_file.h"

#include <filesystem>
#include <fstream>

#include "input_error.h"

namespace jammap::h5 {

Handle open_hdf5_file(const std::string& path) {
  quiet_hdf5();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (status.type() == std::filesystem::file_type::directory)
    throw InputError(path + ": is a directory (expected an HDF5 run file)");
  if (status.type() == std::filesystem::file_type::not_found)
    throw InputError(path + ": no such file (expected an HDF5 run file)");
  if (status.type() == std::filesystem::file_type::none)
    throw InputError(path + ": cannot open: " + error.message() + " (expected an HDF5 run file)");
  if (status.type() != std::filesystem::file_type::regular)
    throw InputError(path + ": not a regular file (expected an HDF5 run file)");
  if (!std::ifstream(path).good()) throw InputError(path + ": cannot open for reading");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 <= 0) throw InputError(path + ": not an HDF5 file (expected an HDF5 run file)");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  // H5Fis_hdf5 only checks the signature: a file cut short still has one.
  if (file < 0) throw InputError(path + ": cannot open: truncated or corrupt HDF5 file");
  return Handle(file, H5Fclose);
}

}  // namespace jammap::h5
