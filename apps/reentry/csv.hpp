// A strict reader of small numeric CSV files: '#' comment lines and blank
// lines ignored, the first other line is the header (names), every further
// line has one decimal number per header field (surrounding blanks allowed;
// nan/inf, empty fields and trailing garbage rejected).
#pragma once

#include <string>
#include <vector>

namespace taylorc::reentry {

struct CsvTable {
  std::string source;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_lines;  // the file line of each row

  // The column with this header name; throws std::runtime_error if absent.
  std::vector<double> column(const std::string& name) const;
};

// Throws std::runtime_error "<path>:<line>: <what>" (or "cannot read").
CsvTable read_csv(const std::string& path);
CsvTable parse_csv(const std::string& text, const std::string& source);

// One number, the whole of `field` (blanks around it allowed); false if not.
bool parse_number(const std::string& field, double& out);

}  // namespace taylorc::reentry
