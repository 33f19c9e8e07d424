// Tables: named columns of numbers (NaN for a missing value) or of text (an ensemble's results,
// one row per case; a run's signals, one row per time), and the Parquet writer.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace blocksim {

struct TableColumn {
  std::string name;
  bool is_text = false;
  std::vector<double> numbers;     // when !is_text
  std::vector<std::string> texts;  // when is_text
  std::size_t size() const { return is_text ? texts.size() : numbers.size(); }
};

// Parquet (format 2, one row group, uncompressed PLAIN pages): numbers as optional DOUBLE
// columns (NaN stored as null), text as optional BYTE_ARRAY UTF8 columns. Readable by pyarrow,
// pandas, polars, DuckDB and Spark. Throws Error when the file cannot be written or the columns
// differ in length.
void write_parquet(const std::string& path, const std::vector<TableColumn>& columns);

}  // namespace blocksim
