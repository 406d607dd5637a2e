// A progress line on stderr (simulated time, steps/s, ETA), only when stderr is a
// terminal, at most once per second.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace jammap {

class ProgressLine {
 public:
  ProgressLine(std::string label, double t_end)
      : label_(std::move(label)),
        t_end_(t_end),
        enabled_(isatty(STDERR_FILENO) != 0),
        start_(Clock::now()),
        last_(start_) {}
  ~ProgressLine() {
    if (enabled_ && printed_) std::fputc('\n', stderr);
  }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Ends the line where the work ended (no stale ETA), with its elapsed time.
  void finish(double t) {
    if (!enabled_ || !printed_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "\r%s: t = %.4g / %.4g tau, done in %.0f s                \n", label_.c_str(), t, t_end_,
                 elapsed);
    printed_ = false;
  }

  void update(double t, std::int64_t steps) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::seconds(1)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = static_cast<double>(steps) / elapsed;
    const double eta = t > 0 ? elapsed * (t_end_ - t) / t : 0;
    std::fprintf(stderr, "\r%s: t = %.4g / %.4g tau, %.3g steps/s, ETA %.0f s   ", label_.c_str(), t, t_end_, rate,
                 eta);
    printed_ = true;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  double t_end_;
  bool enabled_, printed_ = false;
  Clock::time_point start_, last_;
};

}  // namespace jammap
