// Finished runs as `jamana phase` and `jamana propose` read them: JSON outputs of
// `jamana classify` (by path or a list file), and for synthetic data a CSV
// `sigma,mu,phi,seed,regime,t_jam,observed_until` (t_jam empty: not jammed).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "phase.h"

namespace jammap::analysis {

// Opens a text input (a list, a table, a JSON file) for reading, or throws an InputError
// that says what is wrong with the path: no such file, a directory, not a regular file,
// not readable; `expected` says what the file should have been.
std::ifstream open_text_input(const std::string& path, const std::string& expected);

// One path per line; `#` starts a comment; blank lines are skipped.
std::vector<std::string> read_list(const std::string& path);

RunOutcome from_classification_json(const std::string& path);

// Rows of the outcomes CSV; regime is a name of regime_name() ("Flow", "Flow & Jam",
// "Slip & Jam", "Jam", "Undecided"). jammed = t_jam given. source = "CSV:line".
std::vector<RunOutcome> read_outcomes_csv(const std::string& path);

}  // namespace jammap::analysis
