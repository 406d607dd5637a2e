// Checks an output path before any work is done, so that a bad -o fails at once, in one
// line, and never replaces what it names: an input of the same command, a directory, a
// device or pipe (as root, writing "to /dev/null" would replace the device with a file).
// jamsim and jamana both call it on every -o (and jamsim batch on every line's output).
#pragma once

#include <string>
#include <vector>

namespace jammap {

// Throws InputError naming the path and what was wrong when `output`
//  - is an existing directory, or exists and is not a regular file;
//  - is the same file as one of `inputs` (those that exist; links are followed);
//  - lies in a directory that does not exist or that this process cannot write.
void check_output_path(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace jammap
