// The campaign's CSV (reentry montecarlo --out): a header, then one line
// per trajectory in index order; numbers with 17 significant digits (%.17g),
// so a row read back is the same doubles. Columns:
//   index, alpha1..alpha6, sigma1..sigma6 [deg], wind_seed (-1: no wind),
//   outcome, status, t, H, mach, d_deg, r, tau, delta, V, gamma, chi, Q,
//   q_c_max, n_g_max, q_bar_max, violations, steps, gstops, cpu_us
#pragma once

#include <string>
#include <vector>

#include "apps/reentry/campaign.hpp"

namespace taylorc::reentry {

// The header line, with its '\n'.
const std::string& campaign_csv_header();
// One line, with its '\n'. Commas and line breaks in outcome/status become ';' and ' '.
std::string format_campaign_row(const CampaignRow& row);
// One line without its '\n'; false if it is not a complete row (a torn line).
bool parse_campaign_row(const std::string& line, CampaignRow& row);

// A campaign file read back: the rows of its complete lines and the byte
// length of them (header included); a last line without '\n' or not a
// complete row (an interrupted write) is not counted. Throws
// std::runtime_error if the file cannot be read, its header is not the
// campaign header or a complete line before the last is not a row.
struct CampaignFile {
  std::vector<CampaignRow> rows;
  std::size_t valid_bytes = 0;
  bool torn_tail = false;
};
CampaignFile read_campaign_csv(const std::string& path);

}  // namespace taylorc::reentry
