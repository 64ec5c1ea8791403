#include "apps/reentry/campaign_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace taylorc::reentry {

namespace {

constexpr std::size_t kColumns = 34;

std::string clean_text(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == ',') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  }
  return out.empty() ? "-" : out;
}

bool to_double(const std::string& f, double& v) {
  if (f.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size();
}

bool to_int(const std::string& f, std::int64_t& v) {
  if (f.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtoll(f.c_str(), &end, 10);
  return errno == 0 && end == f.c_str() + f.size();
}

}  // namespace

const std::string& campaign_csv_header() {
  static const std::string h =
      "index,alpha1,alpha2,alpha3,alpha4,alpha5,alpha6,sigma1,sigma2,sigma3,sigma4,sigma5,sigma6,wind_seed,"
      "outcome,status,t,H,mach,d_deg,r,tau,delta,V,gamma,chi,Q,q_c_max,n_g_max,q_bar_max,violations,steps,gstops,"
      "cpu_us\n";
  return h;
}

std::string format_campaign_row(const CampaignRow& row) {
  std::string s;
  s.reserve(640);
  char buf[64];
  // std::to_chars with general format and precision 17 writes what
  // printf's %.17g does (the C++ standard defines it so), several times
  // faster than snprintf; the row still reads back as the same doubles.
  const auto put = [&](auto v, char end, auto... format) {
    char* p = std::to_chars(buf, buf + sizeof buf - 1, v, format...).ptr;
    *p++ = end;
    s.append(buf, p);
  };
  const auto num = [&](double v) { put(v, ',', std::chars_format::general, 17); };
  const auto integer = [&](std::int64_t v) { put(static_cast<long long>(v), ','); };
  integer(row.index);
  for (double a : row.alpha_deg) num(a);
  for (double a : row.sigma_deg) num(a);
  integer(row.wind_seed);
  s += clean_text(row.outcome) + ",";
  s += clean_text(row.status) + ",";
  for (double v : {row.t, row.H, row.mach, row.d_deg}) num(v);
  for (double v : row.state) num(v);
  for (double v : {row.q_c_max, row.n_g_max, row.q_bar_max}) num(v);
  integer(row.violations);
  integer(row.steps);
  integer(row.gstops);
  put(row.cpu_us, '\n', std::chars_format::general, 17);
  return s;
}

bool parse_campaign_row(const std::string& line, CampaignRow& row) {
  std::vector<std::string> f;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  if (f.size() != kColumns) return false;
  std::size_t k = 0;
  bool ok = to_int(f[k++], row.index);
  for (double& a : row.alpha_deg) ok = ok && to_double(f[k++], a);
  for (double& a : row.sigma_deg) ok = ok && to_double(f[k++], a);
  ok = ok && to_int(f[k++], row.wind_seed);
  row.outcome = f[k++];
  row.status = f[k++];
  for (double* v : {&row.t, &row.H, &row.mach, &row.d_deg}) ok = ok && to_double(f[k++], *v);
  for (double& v : row.state) ok = ok && to_double(f[k++], v);
  for (double* v : {&row.q_c_max, &row.n_g_max, &row.q_bar_max}) ok = ok && to_double(f[k++], *v);
  for (std::int64_t* v : {&row.violations, &row.steps, &row.gstops}) ok = ok && to_int(f[k++], *v);
  ok = ok && to_double(f[k++], row.cpu_us);
  return ok && !row.outcome.empty() && !row.status.empty();
}

CampaignFile read_campaign_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  CampaignFile out;
  const std::string& header = campaign_csv_header();
  if (text.compare(0, header.size(), header) != 0) {
    if (header.compare(0, text.size(), text) == 0) {  // a torn header: nothing done
      out.torn_tail = !text.empty();
      return out;
    }
    throw std::runtime_error(path + ": not a reentry montecarlo file (its header differs)");
  }
  std::size_t pos = header.size();
  out.valid_bytes = pos;
  int line_no = 1;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    CampaignRow row;
    const bool complete = nl != std::string::npos;
    const std::string line = text.substr(pos, complete ? nl - pos : std::string::npos);
    const bool ok = parse_campaign_row(line, row);
    const bool last = !complete || nl + 1 == text.size();
    if (!complete || !ok) {
      if (!last) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a campaign row");
      out.torn_tail = true;
      break;
    }
    out.rows.push_back(std::move(row));
    pos = nl + 1;
    out.valid_bytes = pos;
  }
  return out;
}

}  // namespace taylorc::reentry
