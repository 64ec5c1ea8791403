#include "apps/reentry/campaign_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "apps/reentry/campaign_csv.hpp"

namespace taylorc::reentry {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

OrderedRowWriter::OrderedRowWriter(const std::string& path, std::int64_t next_index, bool resume,
                                   std::size_t valid_bytes)
    : path_(path), next_(next_index), last_sync_(now_s()) {
  if (path_.empty()) return;
  fd_ = ::open(path_.c_str(), resume ? O_WRONLY : (O_WRONLY | O_CREAT | O_TRUNC), 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  if (resume) {
    // Cut a torn last line, then append after the complete rows.
    if (::ftruncate(fd_, static_cast<off_t>(valid_bytes)) != 0 ||
        ::lseek(fd_, static_cast<off_t>(valid_bytes), SEEK_SET) < 0)
      throw std::runtime_error("cannot repair '" + path_ + "': " + std::strerror(errno));
    if (valid_bytes == 0) write_all(campaign_csv_header());
  } else {
    write_all(campaign_csv_header());
  }
  sync();
}

OrderedRowWriter::~OrderedRowWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void OrderedRowWriter::write_all(const std::string& text) {
  if (fd_ < 0) return;
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd_, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw std::runtime_error("error writing '" + path_ + "': " + std::strerror(w < 0 ? errno : ENOSPC));
    done += static_cast<std::size_t>(w);
  }
}

void OrderedRowWriter::sync() {
  if (fd_ < 0) return;
  if (::fsync(fd_) != 0 && errno != EINVAL)
    throw std::runtime_error("error writing '" + path_ + "': " + std::strerror(errno));
  last_sync_ = now_s();
}

void OrderedRowWriter::put(std::int64_t first, std::vector<CampaignRow>&& rows) {
  pending_.emplace(first, std::move(rows));
  std::string text;
  for (auto it = pending_.begin(); it != pending_.end() && it->first == next_; it = pending_.erase(it)) {
    for (CampaignRow& r : it->second) {
      text += format_campaign_row(r);
      written_.push_back(std::move(r));
    }
    next_ += static_cast<std::int64_t>(it->second.size());
  }
  if (text.empty()) return;
  write_all(text);
  if (now_s() - last_sync_ >= 1.0) sync();
}

std::int64_t OrderedRowWriter::finish() {
  std::int64_t dropped = 0;
  for (const auto& [first, rows] : pending_) dropped += static_cast<std::int64_t>(rows.size());
  pending_.clear();
  sync();
  return dropped;
}

}  // namespace taylorc::reentry
