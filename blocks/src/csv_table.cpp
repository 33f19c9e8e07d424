#include "csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim::support {
namespace {

constexpr std::size_t kMaxBytes = 64u << 20, kMaxRows = 1000000, kMaxColumns = 1000;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

CsvTable read_csv_table(const std::string& path, const char* param) {
  std::string text;
  const std::string why = read_regular_file(path, kMaxBytes, text);
  const std::string shown = "\"" + excerpt(path, 200) + "\"";
  if (!why.empty()) throw ParamError(param, "cannot read " + shown + ": " + why);
  // Messages quote at most 12 characters of a field, and no header name: the file may be
  // anything (a token, a password file), and is not the user's to print.
  auto fail = [&](std::size_t line, const std::string& what) {
    return ParamError(param, shown + " line " + std::to_string(line) + ": " + what);
  };
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte-order mark
  std::istringstream in(std::move(text));
  CsvTable t;
  std::vector<double> values;
  std::string line;
  std::size_t number = 0, rows = 0;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    const auto fields = split(line);
    if (t.header.empty()) {
      if (fields.size() > kMaxColumns) throw fail(number, "more than 1000 columns");
      for (const auto& f : fields) {
        const std::string name = trim(f);
        if (name.empty()) throw fail(number, "a column has no name (header row expected)");
        for (const auto& h : t.header)
          if (h == name) throw fail(number, "a column name appears twice");
        t.header.push_back(name);
      }
      continue;
    }
    if (fields.size() != t.header.size())
      throw fail(number, "has " + std::to_string(fields.size()) + " fields, the header " +
                             std::to_string(t.header.size()));
    if (++rows > kMaxRows) throw fail(number, "more than 1000000 rows");
    for (std::size_t j = 0; j < fields.size(); ++j) {
      const std::string f = trim(fields[j]);
      char* end = nullptr;
      const double x = f.empty() ? NAN : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || !std::isfinite(x))  // all of it
        throw fail(number, "field " + std::to_string(j + 1) + " (\"" + excerpt(f, 12) +
                               "\") is not a finite number");
      values.push_back(x);
    }
  }
  if (t.header.empty()) throw ParamError(param, shown + " is empty (no header row)");
  const auto cols = static_cast<Eigen::Index>(t.header.size());
  t.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(rows), cols);
  return t;
}

}  // namespace blocksim::support
