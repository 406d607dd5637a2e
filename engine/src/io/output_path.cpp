#include "output_path.h"

#include <unistd.h>

#include <filesystem>

#include "input_error.h"

namespace jammap {

namespace fs = std::filesystem;

void check_output_path(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code error;
  const fs::path out(output);
  const fs::file_status status = fs::status(out, error);
  if (fs::exists(status)) {
    if (fs::is_directory(status)) throw InputError(output + ": is a directory (expected the path of a file to write)");
    if (!fs::is_regular_file(status))
      throw InputError(output + ": exists and is not a regular file (a device, pipe or socket); write to a file");
    for (const std::string& input : inputs) {
      if (!input.empty() && fs::exists(input, error) && fs::equivalent(out, input, error))
        throw InputError(output + ": is an input of this command (" + input + "); it would be overwritten");
    }
  }
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, error))
    throw InputError(output + ": directory " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(output + ": directory " + parent.string() + " is not writable");
}

}  // namespace jammap
