// A progress bar on stderr for long runs: done/total, percent, rate, ETA,
// redrawn at most 10 times a second on one line ('\r'); only when asked
// (`on`) or, with `auto`, when stderr is a terminal.
//
//   ProgressBar bar(ProgressMode::automatic, 5000, "montecarlo");
//   bar.update(done);   // any time; cheap when not redrawn
//   bar.finish();       // clears the line
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace taylorc::reentry {

enum class ProgressMode { automatic, on, off };
ProgressMode parse_progress_mode(const std::string& name);  // auto | on | off; throws std::invalid_argument

class ProgressBar {
 public:
  ProgressBar(ProgressMode mode, std::int64_t total, std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  bool enabled() const { return enabled_; }
  void set_total(std::int64_t total) { total_ = total; }
  void update(std::int64_t done);
  void finish();

  // The line for `done` of `total` after `elapsed_s` (without '\r'), e.g.
  // "montecarlo [#######-------------] 1234/5000  24.7%  812/s  ETA 4.6 s".
  static std::string format(const std::string& label, std::int64_t done, std::int64_t total, double elapsed_s);

 private:
  bool enabled_ = false;
  std::int64_t total_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace taylorc::reentry
