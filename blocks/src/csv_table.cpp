#include "csv_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "blocksim/errors.hpp"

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

// At most 40 characters of a field for a message, non-printable ones as '?'.
std::string printable(const std::string& f) {
  std::string out = f.substr(0, 40);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

CsvTable read_csv_table(const std::string& path, const char* param) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParamError(param, "cannot open \"" + path + "\"");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  if (size > kMaxBytes)
    throw ParamError(param,
                     "\"" + path + "\" is larger than 64 MiB (" + std::to_string(size) + " bytes)");
  in.seekg(0);
  auto fail = [&](std::size_t line, const std::string& what) {
    return ParamError(param, "\"" + path + "\" line " + std::to_string(line) + ": " + what);
  };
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
          if (h == name) throw fail(number, "column \"" + name + "\" appears twice");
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
        throw fail(number, "field " + std::to_string(j + 1) + " (\"" + printable(f) +
                               "\") is not a finite number");
      values.push_back(x);
    }
  }
  if (t.header.empty()) throw ParamError(param, "\"" + path + "\" is empty (no header row)");
  const auto cols = static_cast<Eigen::Index>(t.header.size());
  t.data = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(rows), cols);
  return t;
}

}  // namespace blocksim::support
