// The campaign's output file as it grows: finished chunks arrive in any
// order, rows reach the file in index order (chunks held until the ones
// before them are in), each chunk's lines in one write(2), fsync'ed at most
// once a second and at the end. So the file is, at every moment, a valid
// campaign CSV of the indices 0..k-1 (a kill can at worst tear the last
// line, which read_campaign_csv drops): the checkpoint `--resume` goes on from.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

class OrderedRowWriter {
 public:
  // An empty path: rows are only collected (no file). `resume`: the file
  // exists with rows 0..next_index-1 in its first `valid_bytes` bytes (a
  // torn tail is cut off); otherwise it is created (truncated) with the header.
  // Throws std::runtime_error (one line) if the file cannot be opened.
  OrderedRowWriter(const std::string& path, std::int64_t next_index, bool resume, std::size_t valid_bytes);
  ~OrderedRowWriter();
  OrderedRowWriter(const OrderedRowWriter&) = delete;
  OrderedRowWriter& operator=(const OrderedRowWriter&) = delete;

  // A finished chunk of rows (first index `first`); not thread-safe (the
  // runner calls it under its lock). Throws std::runtime_error on a write error.
  void put(std::int64_t first, std::vector<CampaignRow>&& rows);
  // Rows in the file (and in rows()) so far: indices 0..next_index()-1 of this run's range.
  std::int64_t next_index() const { return next_; }
  // The rows written by this writer, in index order.
  const std::vector<CampaignRow>& rows() const { return written_; }
  // Flushes and fsyncs; rows still waiting for an earlier chunk are dropped
  // (returned count). Throws on a write error.
  std::int64_t finish();

 private:
  void write_all(const std::string& text);
  void sync();

  std::string path_;
  int fd_ = -1;
  std::int64_t next_ = 0;
  std::map<std::int64_t, std::vector<CampaignRow>> pending_;
  std::vector<CampaignRow> written_;
  double last_sync_ = 0.0;
};

}  // namespace taylorc::reentry
