#include "apps/reentry/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

namespace taylorc::reentry {

ProgressMode parse_progress_mode(const std::string& name) {
  if (name == "auto") return ProgressMode::automatic;
  if (name == "on") return ProgressMode::on;
  if (name == "off") return ProgressMode::off;
  throw std::invalid_argument("--progress: '" + name + "' (auto, on or off)");
}

ProgressBar::ProgressBar(ProgressMode mode, std::int64_t total, std::string label)
    : enabled_(mode == ProgressMode::on || (mode == ProgressMode::automatic && ::isatty(STDERR_FILENO))),
      total_(total),
      label_(std::move(label)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

std::string ProgressBar::format(const std::string& label, std::int64_t done, std::int64_t total, double elapsed_s) {
  constexpr int width = 24;
  const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(frac * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar += std::string(static_cast<std::size_t>(width - filled), '-');
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  char eta[32] = "ETA -";
  if (rate > 0) {
    const double left = static_cast<double>(total - done) / rate;
    if (left < 120) std::snprintf(eta, sizeof eta, "ETA %.1f s", left);
    else std::snprintf(eta, sizeof eta, "ETA %.0f min", left / 60.0);
  }
  char buf[256];
  // Slow items (tables' batches) get decimals.
  std::snprintf(
      buf, sizeof buf, rate < 10 ? "%s [%s] %lld/%lld %5.1f%%  %.2f/s  %s" : "%s [%s] %lld/%lld %5.1f%%  %.0f/s  %s",
      label.c_str(), bar.c_str(), static_cast<long long>(done), static_cast<long long>(total), 100.0 * frac, rate, eta);
  return buf;
}

void ProgressBar::update(std::int64_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100) && done < total_) return;
  last_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s\033[K", format(label_, done, total_, elapsed).c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace taylorc::reentry
