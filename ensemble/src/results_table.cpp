#include "blocksim/ensemble/results_table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim {
namespace {

TableColumn numbers(std::string name, std::vector<double> values) {
  TableColumn c;
  c.name = std::move(name);
  c.numbers = std::move(values);
  return c;
}

TableColumn texts(std::string name, std::vector<std::string> values) {
  TableColumn c;
  c.name = std::move(name);
  c.is_text = true;
  c.texts = std::move(values);
  return c;
}

// Column k of a case-major table with `width` columns.
std::vector<double> column(const std::vector<double>& table, std::size_t width, std::size_t k) {
  std::vector<double> out;
  for (std::size_t i = k; i < table.size(); i += width) out.push_back(table[i]);
  return out;
}

std::string extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void check_lengths(const std::vector<TableColumn>& columns) {
  for (const auto& c : columns)
    if (c.size() != columns.front().size())
      throw Error("table column \"" + c.name + "\" has " + std::to_string(c.size()) + " rows, \"" +
                  columns.front().name + "\" " + std::to_string(columns.front().size()));
}

std::string csv_field(const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void write_table_json(std::ostream& os, const std::vector<TableColumn>& columns) {
  nlohmann::ordered_json doc, data = nlohmann::ordered_json::object();
  doc["columns"] = nlohmann::ordered_json::array();
  for (const auto& c : columns) {
    doc["columns"].push_back(c.name);
    if (c.is_text)
      data[c.name] = c.texts;
    else
      data[c.name] = c.numbers;  // NaN dumps as null
  }
  doc["data"] = std::move(data);
  os << doc.dump() << "\n";
}

}  // namespace

std::vector<TableColumn> results_table(const EnsembleResult& r) {
  const std::size_t n = r.status.size();
  std::vector<TableColumn> out;
  std::vector<double> index(n), t_fail = r.t_fail, recompiled, steps;
  for (std::size_t i = 0; i < n; ++i) index[i] = static_cast<double>(i);
  out.push_back(numbers("case", index));
  for (std::size_t j = 0; j < r.cases.names.size(); ++j) {
    const bool all_numbers = std::all_of(r.cases.rows.begin(), r.cases.rows.end(),
                                         [j](const auto& row) { return row[j].is_number(); });
    std::vector<double> xs;
    std::vector<std::string> ts;
    for (const auto& row : r.cases.rows)
      all_numbers ? xs.push_back(row[j].get<double>()) : ts.push_back(row[j].dump());
    out.push_back(all_numbers ? numbers(r.cases.names[j], xs) : texts(r.cases.names[j], ts));
  }
  std::vector<std::string> status;
  for (const auto s : r.status) status.push_back(to_string(s));
  for (const char c : r.recompiled) recompiled.push_back(c ? 1 : 0);
  for (const long s : r.steps) steps.push_back(static_cast<double>(s));
  out.push_back(texts("status", status));
  out.push_back(texts("message", r.message));
  out.push_back(numbers("t_fail", t_fail));
  out.push_back(numbers("recompiled", recompiled));
  out.push_back(numbers("steps", steps));
  for (std::size_t k = 0; k < r.metric_columns.size(); ++k)
    out.push_back(numbers(r.metric_columns[k], column(r.metrics, r.metric_columns.size(), k)));
  for (std::size_t k = 0; k < r.final_columns.size(); ++k)
    out.push_back(numbers(r.final_columns[k], column(r.finals, r.final_columns.size(), k)));
  return out;
}

void check_table_path(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(
        path + ": is a directory",
        "give a file name such as " + (std::filesystem::path(path) / "results.csv").string());
  check_output_path(path);  // empty, NUL, FIFO, device, missing or unwritable folder
  const std::string ext = extension(path);
  if (ext != ".csv" && ext != ".json" && ext != ".parquet")
    throw ParamError(
        "out",
        path + ": unknown table format \"" + (ext.empty() ? std::string("(none)") : ext) + "\"",
        "name the file .csv, .json or .parquet");
}

void write_table(const std::string& path, const std::vector<TableColumn>& columns) {
  check_table_path(path);
  check_lengths(columns);
  const std::string ext = extension(path);
  if (ext == ".parquet") return write_parquet(path, columns);
  OutputFile file(path);  // whole or not at all
  ext == ".csv" ? write_table_csv(file.stream(), columns)
                : write_table_json(file.stream(), columns);
  file.commit();
}

void write_table_csv(std::ostream& os, const std::vector<TableColumn>& columns) {
  if (columns.empty()) return;
  check_lengths(columns);
  for (std::size_t k = 0; k < columns.size(); ++k)
    os << (k ? "," : "") << csv_field(columns[k].name);
  os << "\n";
  char buf[32];
  for (std::size_t i = 0; i < columns.front().size(); ++i) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const TableColumn& c = columns[k];
      if (k) os << ',';
      if (c.is_text) {
        os << csv_field(c.texts[i]);
      } else if (!std::isnan(c.numbers[i])) {
        std::snprintf(buf, sizeof buf, "%.17g", c.numbers[i]);
        os << buf;
      }
    }
    os << "\n";
  }
}

}  // namespace blocksim
