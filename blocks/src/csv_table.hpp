// Reading a numeric CSV table with a header row (FromTable's file); internal to the block
// library.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace blocksim::support {

struct CsvTable {
  std::vector<std::string> header;  // the names of the columns
  Eigen::MatrixXd data;             // one row per data line
};

// Reads `path`: a header row of names, then rows of as many finite numbers, comma-separated
// (blank lines and a trailing newline are allowed; no quoting). At most 64 MiB, 1e6 rows and
// 1000 columns. Throws ParamError(param) naming the file and the line on anything else (an
// unreadable file, a missing or duplicate name, a short row, a field that is not a number).
CsvTable read_csv_table(const std::string& path, const char* param);

}  // namespace blocksim::support
