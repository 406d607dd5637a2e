#include "batch.h"
#include "output_path.h"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "commands.h"
#include "interrupt.h"
#include "output_error.h"
#include "scene_json.h"

namespace jammap {

std::vector<BatchEntry> read_batch_list(const std::string& list_path) {
  std::ifstream in(list_path);
  if (!in) throw std::invalid_argument(list_path + ": cannot open the batch list");
  std::vector<BatchEntry> entries;
  std::set<std::string> outputs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = list_path + ":" + std::to_string(number);
    // A comment is a '#' that starts a word: one inside a path (run#2.h5) is part of it.
    for (std::size_t hash = line.find('#'); hash != std::string::npos; hash = line.find('#', hash + 1))
      if (hash == 0 || std::isspace(static_cast<unsigned char>(line[hash - 1]))) {
        line.erase(hash);
        break;
      }
    std::istringstream fields(line);
    std::vector<std::string> words;
    for (std::string w; fields >> w;) words.push_back(w);
    if (words.empty()) continue;
    if (words.size() != 3)
      throw std::invalid_argument(where + ": expected SCENE FROM OUTPUT (FROM may be -), got " +
                                  std::to_string(words.size()) + " fields");
    if (!outputs.insert(words[2]).second)
      throw std::invalid_argument(where + ": output " + words[2] + " appears twice in the list");
    BatchEntry e;
    e.scene_path = words[0];
    e.from = words[1] == "-" ? "" : words[1];
    e.output = words[2];
    try {
      check_output_path(e.output, {e.scene_path, e.from, list_path});
    } catch (const std::exception& error) {
      throw std::invalid_argument(where + ": " + error.what());
    }
    try {
      e.scene = load_scene(e.scene_path);
    } catch (const std::exception& error) {
      const std::string what = error.what();
      const bool names_file = what.rfind(e.scene_path, 0) == 0;
      throw std::invalid_argument(where + ": " + (names_file ? what : e.scene_path + ": " + what));
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) throw std::invalid_argument(list_path + ": expected at least one run, got none");
  return entries;
}

int batch_command(const std::vector<BatchEntry>& entries, bool resume, int threads) {
  const auto start = std::chrono::steady_clock::now();
  int failed_numerically = 0, failed_writing = 0, failed_otherwise = 0;
  for (const BatchEntry& e : entries) {
    try {
      run_command(e.scene, e.from, e.output, resume, threads);
    } catch (const Interrupted&) {
      throw;  // a signal ends the whole batch; --resume continues it where it stopped
    } catch (const NumericalError& error) {
      ++failed_numerically;
      std::fprintf(stderr, "jamsim batch: %s: numerical failure: %s\n", e.output.c_str(), error.what());
    } catch (const OutputError& error) {
      ++failed_writing;
      std::fprintf(stderr, "jamsim batch: %s\n", error.what());
    } catch (const std::exception& error) {
      ++failed_otherwise;
      std::fprintf(stderr, "jamsim batch: %s: %s\n", e.output.c_str(), error.what());
    }
  }
  const int failed = failed_numerically + failed_writing + failed_otherwise;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("jamsim batch: %zu of %zu runs written, %d failed, %.4g s wall\n", entries.size() - failed,
              entries.size(), failed, wall);
  if (failed > 0) std::fprintf(stderr, "jamsim batch: %d of %zu runs failed\n", failed, entries.size());
  return failed_numerically > 0 ? 3 : failed_writing > 0 ? 4 : failed_otherwise > 0 ? 2 : 0;
}

}  // namespace jammap
