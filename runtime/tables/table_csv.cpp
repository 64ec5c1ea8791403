#include "runtime/tables/table_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace taylorc::tables {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// Reads the non-comment lines of a CSV with a fixed header.
class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source, std::string_view header) : in_(in), source_(std::move(source)) {
    if (!next()) fail("empty file, expected the header '" + std::string(header) + "'");
    if (fields_[0].starts_with("\xEF\xBB\xBF")) fields_[0].remove_prefix(3);  // UTF-8 BOM
    std::string joined;
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (i > 0) joined += ',';
      joined += fields_[i];
    }
    if (joined != header) fail("expected the header '" + std::string(header) + "', got '" + joined + "'");
  }

  // Advances to the next data line; false at the end.
  bool next() {
    while (std::getline(in_, line_)) {
      ++line_number_;
      const std::string_view t = trim(line_);
      if (t.empty() || t.front() == '#') continue;
      fields_ = split_fields(line_);
      return true;
    }
    return false;
  }

  const std::vector<std::string_view>& fields() const { return fields_; }
  int line_number() const { return line_number_; }

  double number(std::size_t field, const char* name) const {
    std::string_view s = fields_[field];
    if (s.empty()) fail(std::string("missing value for ") + name);
    if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'

    double value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size())
      fail(std::string("bad number '") + std::string(s) + "' for " + name);
    if (!std::isfinite(value)) fail(std::string(name) + " is not finite");
    return value;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(source_ + ":" + std::to_string(line_number_) + ": " + what);
  }

 private:
  std::istream& in_;
  std::string source_;
  std::string line_;
  std::vector<std::string_view> fields_;  // views into line_
  int line_number_ = 0;
};

std::ifstream open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open table file '" + path + "'");
  return in;
}

std::string to_text(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, ec == std::errc() ? end : buffer);
}

void check_increasing(const CsvReader& csv, const std::vector<double>& x) {
  if (x.size() > 1 && !(x.back() > x[x.size() - 2]))
    csv.fail("x must increase strictly (" + to_text(x.back()) + " after " + to_text(x[x.size() - 2]) + ")");
}

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

TablePoints parse_points_csv(std::istream& in, const std::string& source) {
  CsvReader csv(in, source, "x,y");
  std::vector<double> x, y;
  while (csv.next()) {
    if (csv.fields().size() != 2) csv.fail("expected 2 fields 'x,y', got " + std::to_string(csv.fields().size()));
    x.push_back(csv.number(0, "x"));
    y.push_back(csv.number(1, "y"));
    check_increasing(csv, x);
  }
  if (x.size() < 2) csv.fail("needs at least 2 points, got " + std::to_string(x.size()));
  return {to_vector(x), to_vector(y)};
}

Table parse_coeffs_csv(std::istream& in, const std::string& source) {
  CsvReader csv(in, source, "x,c0,c1,c2,c3");
  static const char* const names[] = {"x", "c0", "c1", "c2", "c3"};
  std::vector<double> knots;
  std::vector<std::array<double, 4>> rows;
  bool ended = false;  // the knot-only final line has been read
  while (csv.next()) {
    const auto& f = csv.fields();
    if (ended) csv.fail("data after the final knot line");
    if (f.size() != 1 && f.size() != 5)
      csv.fail("expected 5 fields 'x,c0,c1,c2,c3' (or the final knot alone), got " + std::to_string(f.size()));
    knots.push_back(csv.number(0, "x"));
    check_increasing(csv, knots);
    const bool knot_only = f.size() == 1 || (f[1].empty() && f[2].empty() && f[3].empty() && f[4].empty());
    if (knot_only) {
      ended = true;
      continue;
    }
    std::array<double, 4> c{};
    for (int k = 0; k < 4; ++k) c[k] = csv.number(k + 1, names[k + 1]);
    rows.push_back(c);
  }
  if (!ended) csv.fail("missing the final knot line (x_n with no coefficients)");
  if (rows.empty()) csv.fail("needs at least one segment before the final knot");
  SegmentCoefficients coefficients(static_cast<Eigen::Index>(rows.size()), 4);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 4; ++k) coefficients(static_cast<Eigen::Index>(i), k) = rows[i][k];
  return Table(to_vector(knots), std::move(coefficients));
}

TablePoints read_points_csv(const std::string& path) {
  std::ifstream in = open(path);
  return parse_points_csv(in, path);
}

Table read_coeffs_csv(const std::string& path) {
  std::ifstream in = open(path);
  return parse_coeffs_csv(in, path);
}

void write_coeffs_csv(const Table& table, std::ostream& out) {
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "x,c0,c1,c2,c3\n";
  for (int i = 0; i < table.segments(); ++i) {
    const auto c = table.coefficients().row(i);
    out << table.knots()[i] << ',' << c[0] << ',' << c[1] << ',' << c[2] << ',' << c[3] << '\n';
  }
  out << table.back() << '\n';
}

void write_coeffs_csv(const Table& table, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write table file '" + path + "'");
  write_coeffs_csv(table, out);
  if (!out) throw std::runtime_error("error writing table file '" + path + "'");
}

}  // namespace taylorc::tables
