// Wall-clock time per named stage of the step (Box2D style). The profile is written
// to the run file's /jammap/timing group (io/report_json.h), never into hashed
// physics content.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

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

  // Times consecutive stages: lap(s) books the time since the previous lap (or the
  // start) to s, so that every stage's time is measured, never computed by
  // subtracting another's. Used by one thread only (thread 0 inside a parallel region).
  class Laps {
   public:
    explicit Laps(StageProfile& p) : profile_(p), last_(Clock::now()) {}
    void lap(Stage s) {
      const Clock::time_point now = Clock::now();
      profile_.add(s, std::chrono::duration<double>(now - last_).count());
      last_ = now;
    }
    Laps(const Laps&) = delete;
    Laps& operator=(const Laps&) = delete;

   private:
    StageProfile& profile_;
    Clock::time_point last_;
  };

  void add(Stage s, double seconds) { seconds_[static_cast<std::size_t>(s)] += seconds; }
  double seconds(Stage s) const { return seconds_[static_cast<std::size_t>(s)]; }
  double total() const {
    double t = 0;
    for (double s : seconds_) t += s;
    return t;
  }

 private:
  std::array<double, static_cast<std::size_t>(Stage::count)> seconds_{};
};

}  // namespace jammap
