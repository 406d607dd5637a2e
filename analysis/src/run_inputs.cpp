#include "run_inputs.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "input_error.h"

namespace jammap::analysis {
namespace {

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r"));
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::ifstream open_text_input(const std::string& path, const std::string& expected) {
  namespace fs = std::filesystem;
  std::error_code error;
  const auto type = fs::status(path, error).type();
  if (type == fs::file_type::not_found) throw InputError(path + ": no such file (expected " + expected + ")");
  if (type == fs::file_type::directory) throw InputError(path + ": is a directory (expected " + expected + ")");
  if (type == fs::file_type::none)
    throw InputError(path + ": cannot open: " + error.message() + " (expected " + expected + ")");
  // A FIFO or character device is allowed (a process substitution <(...) is one).
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno) + " (expected " + expected + ")");
  return in;
}

std::vector<std::string> read_list(const std::string& path) {
  std::ifstream in = open_text_input(path, "a list of run files, one per line");
  std::vector<std::string> files;
  for (std::string line; std::getline(in, line);) {
    line = trim(line);
    if (!line.empty() && line[0] != '#') files.push_back(line);
  }
  if (files.empty()) throw InputError(path + ": empty list (expected one run file per line)");
  return files;
}

RunOutcome from_classification_json(const std::string& path) {
  std::ifstream in = open_text_input(path, "a jamana classify JSON output");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    RunOutcome r;
    const auto& p = j.at("parameters");
    r.sigma = p.at("sigma").get<double>(), r.mu = p.at("mu").get<double>(), r.phi = p.at("phi").get<double>();
    r.seed = p.at("seed").get<std::uint64_t>();
    const auto regime = regime_from_name(j.at("regime").get<std::string>());
    if (!regime) throw InputError(path + ": unknown regime " + j.at("regime").dump());
    r.regime = *regime;
    r.jammed = j.at("jammed").get<bool>();
    if (!j.at("t_jam").is_null()) r.t_jam = j.at("t_jam").get<double>();
    r.observed_until = j.at("observed_until").get<double>();
    r.source = path;
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a jamana classify output (" + std::string(e.what()) + ")");
  }
}

std::vector<RunOutcome> read_outcomes_csv(const std::string& path) {
  const std::string expected = "a CSV with header sigma,mu,phi,seed,regime,t_jam,observed_until";
  std::ifstream in = open_text_input(path, expected);
  std::string line;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line))
    if (!trim(line).empty() && trim(line)[0] != '#') header = split(line);
  std::vector<long> column;
  for (const char* name : {"sigma", "mu", "phi", "seed", "regime", "t_jam", "observed_until"}) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path + ": no column " + name + " (expected " + expected + ")");
    column.push_back(it - header.begin());
  }
  std::vector<RunOutcome> runs;
  for (int number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = path + ": line " + std::to_string(number) + ": ";
    auto cell = [&](std::size_t k) -> const std::string& {
      if (static_cast<std::size_t>(column[k]) >= cells.size()) throw InputError(where + "too few columns");
      return cells[static_cast<std::size_t>(column[k])];
    };
    auto number_at = [&](std::size_t k) {
      try {
        std::size_t used = 0;
        const double x = std::stod(cell(k), &used);
        if (used == cell(k).size() && std::isfinite(x)) return x;
      } catch (const std::exception&) {
      }
      throw InputError(where + "expected a number in column " + header[static_cast<std::size_t>(column[k])] +
                       ", got \"" + cell(k) + "\"");
    };
    RunOutcome r;
    r.sigma = number_at(0), r.mu = number_at(1), r.phi = number_at(2);
    const double seed = number_at(3);
    if (seed < 0 || seed != std::floor(seed)) throw InputError(where + "seed: expected a non-negative integer");
    r.seed = static_cast<std::uint64_t>(seed);
    const auto regime = regime_from_name(cell(4));
    if (!regime)
      throw InputError(where + "regime: expected Flow, Flow & Jam, Slip & Jam, Jam or Undecided, got \"" + cell(4) +
                       "\"");
    r.regime = *regime;
    if (!cell(5).empty()) r.t_jam = number_at(5);
    r.jammed = r.t_jam.has_value();
    r.observed_until = number_at(6);
    r.source = path + ":" + std::to_string(number);
    runs.push_back(r);
  }
  return runs;
}

}  // namespace jammap::analysis
