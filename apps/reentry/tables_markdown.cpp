// reentry tables --markdown: our batch times next to the paper's (bench_paper.hpp).
#include <cstdio>
#include <sstream>

#include "apps/reentry/bench_paper.hpp"
#include "apps/reentry/report.hpp"
#include "apps/reentry/tables.hpp"

namespace taylorc::reentry {

namespace {

void ratio_table(std::ostringstream& o, const std::vector<RatioRow>& rows, bool gstop, double scale) {
  o << "| eps | wind | RKF [s] ours (per 5,000) | model | TSI [s] ours (per 5,000) | RKF/TSI ours | RKF [s] paper | "
       "RKF/TSI paper |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  for (const RatioRow& r : rows) {
    const PaperBatch* p = paper_batch(r.eps);
    const auto paper = paper_ratio(r.eps, gstop, r.wind);
    o << "| " << format_number("%.0e", r.eps) << " | " << (r.wind ? "random" : "none") << " | "
      << format_number("%.3f", r.rkf_cpu_s * scale) << " | " << r.rkf_model << " | "
      << format_number("%.3f", r.tsi_cpu_s * scale) << " | " << format_number("%.2f", r.ratio) << " | ";
    if (p)
      o << format_number("%.4g", gstop ? (r.wind ? p->rkf_gstop_s_wind : p->rkf_gstop_s_no_wind)
                                       : (r.wind ? p->rkf_s_wind : p->rkf_s_no_wind));
    else o << "-";
    o << " | " << (paper ? format_number("%.2f", *paper) : "-") << " |\n";
  }
}

}  // namespace

std::string tables_markdown(const TablesOptions& o, const TablesResult& r) {
  const double scale = r.n > 0 ? static_cast<double>(kPaperBatchSize) / static_cast<double>(r.n) : 0.0;
  std::ostringstream out;
  out << "# reentry tables: N = " << r.n << " trajectories per batch (seed " << o.draw.seed << ", controls "
      << to_string(o.draw.controls) << ", backend " << to_string(o.backend)
      << (o.backend == Backend::jit ? ", shape " + o.jit_shape : std::string()) << ")\n\n";
  if (!r.complete)
    out << "Stopped before the end: these tables are of the first " << r.n << " of the " << o.draw.n
        << " trajectories asked for (the same draws; `--checkpoint FILE --resume` goes on).\n\n";
  out << "Times: CPU seconds of the whole batch summed over threads, scaled to 5,000 trajectories (x"
      << format_number("%.4g", scale)
      << "); the paper's: 5,000 trajectories on an Intel Core i7 at 1.60 GHz (Bergsma & Mooij 2016).\n\n";
  out << "## Table 2: optimal fixed TSI order\n\n";
  out << "| eps | wind | order ours | TSI [s] ours | order paper | TSI [s] paper | ours / paper | taem |\n";
  out << "|---|---|---|---|---|---|---|---|\n";
  for (const BatchCell& c : r.table2) {
    const PaperBatch* p = paper_batch(c.eps);
    out << "| " << format_number("%.0e", c.eps) << " | " << (c.wind ? "random" : "none") << " | " << c.order << " | "
        << format_number("%.3f", c.cpu_s * scale) << " | ";
    if (p) {
      const double ps = c.wind ? p->tsi_s_wind : p->tsi_s_no_wind;
      out << (c.wind ? p->order_wind : p->order_no_wind) << " | " << format_number("%.3f", ps) << " | "
          << format_number("%.3f", c.cpu_s * scale / ps);
    } else {
      out << "- | - | -";
    }
    out << " | " << c.taem << "/" << r.n << " |\n";
  }
  out << "\n## Table 5: RKF5(6) without G-stop\n\n";
  ratio_table(out, r.table5, false, scale);
  out << "\n## Table 6: RKF5(6) with G-stop\n\n";
  ratio_table(out, r.table6, true, scale);
  if (!r.extras.empty()) {
    out << "\n## Beside them: every method's batch [s per 5,000]\n\n";
    out << "| eps | wind | method | model | order | CPU [s] | terminal | taem |\n|---|---|---|---|---|---|---|---|\n";
    for (const BatchCell& c : r.extras)
      out << "| " << format_number("%.0e", c.eps) << " | " << (c.wind ? "random" : "none") << " | " << c.method << " | "
          << c.model << " | " << (c.method == "tsi" ? (c.order ? std::to_string(c.order) : "auto") : "-") << " | "
          << format_number("%.3f", c.cpu_s * scale) << " | " << c.terminal << " | " << c.taem << " |\n";
  }
  return out.str();
}

}  // namespace taylorc::reentry
