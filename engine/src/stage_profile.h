// Wall-clock time per named stage of the step (Box2D style). The profile is written
// to the run file's /jammap/timing group, never into hashed physics content.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace jammap {

enum class Stage { kick, drift, neighbours, pair_forces, plate, observe, write, count };

inline constexpr std::array<const char*, static_cast<std::size_t>(Stage::count)> stage_names{
    "kick", "drift", "neighbours", "pair_forces", "plate", "observe", "write"};

class StageProfile {
 public:
  using Clock = std::chrono::steady_clock;

  // Times the enclosing scope as `stage`.
  class Scope {
   public:
    Scope(StageProfile& p, Stage s) : profile_(p), stage_(s), start_(Clock::now()) {}
    ~Scope() { profile_.add(stage_, std::chrono::duration<double>(Clock::now() - start_).count()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    StageProfile& profile_;
    Stage stage_;
    Clock::time_point start_;
  };

  void add(Stage s, double seconds) { seconds_[static_cast<std::size_t>(s)] += seconds; }
  double seconds(Stage s) const { return seconds_[static_cast<std::size_t>(s)]; }
  double total() const {
    double t = 0;
    for (double s : seconds_) t += s;
    return t;
  }
  nlohmann::json to_json() const {
    nlohmann::json j;
    for (std::size_t k = 0; k < seconds_.size(); ++k) j[stage_names[k]] = seconds_[k];
    return j;
  }

 private:
  std::array<double, static_cast<std::size_t>(Stage::count)> seconds_{};
};

}  // namespace jammap
