// An ensemble's results as a table (one row per case) and the table's files, the format chosen by
// the extension: what `blocksim sweep` writes.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "blocksim/ensemble/ensemble.hpp"
#include "blocksim/table.hpp"

namespace blocksim {

// Columns: "case" (index), one per parameter (numbers when every value of the column is a number,
// else the values' JSON text), "status" (ok, failed, interrupted, not run), "message", "t_fail",
// "recompiled" (0/1), "steps", then the metric columns ("motor.y.overshoot", ...) and the final
// values. Traces are not part of it.
std::vector<TableColumn> results_table(const EnsembleResult& r);

// Throws unless `path` can name a table file: ParamError for an extension other than .csv, .json
// and .parquet, Error for a directory. write_table calls it; front ends may call it before the
// work whose results it will hold.
void check_table_path(const std::string& path);

// By extension: .csv (write_table_csv), .json ({"columns": [names], "data": {name: [values]}},
// NaN as null), .parquet (write_parquet). Throws Error when the file cannot be written or the
// columns differ in length.
void write_table(const std::string& path, const std::vector<TableColumn>& columns);

// A header row, then one line per row: numbers with 17 significant digits (%.17g, they read back
// exactly), NaN as an empty field; names and text quoted per RFC 4180 when they hold a comma, a
// double quote or a line break, or begin or end with a space. Lines end with "\n".
void write_table_csv(std::ostream& os, const std::vector<TableColumn>& columns);

}  // namespace blocksim
