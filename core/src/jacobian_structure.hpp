// Sparsity patterns of Jacobians (internal to the simulator): compressed columns, the band a
// pattern spans, and the column colouring that lets one directional derivative give several
// columns at once.
#pragma once

#include <vector>

#include "blocksim/block.hpp"

namespace blocksim::sim {

// An n x n pattern in compressed sparse columns: the rows of column j are
// row[col_start[j] .. col_start[j + 1]), ascending.
struct CscPattern {
  int n = 0;
  std::vector<int> col_start{0};
  std::vector<int> row;
  int nnz() const { return static_cast<int>(row.size()); }
};

// Builds the pattern whose row i has the entries cols[row_start[i] .. row_start[i + 1]) (any
// order, no duplicates), plus the whole diagonal (which CVODE's I - gamma J fills anyway, and
// which KLU needs in the pattern to form it in place). Linear in n + nnz.
CscPattern pattern_from_rows(int n, const std::vector<int>& row_start,
                             const std::vector<int>& cols);

// Row i of the pattern has its entries in columns [i - lower, i + upper].
struct JacobianBand {
  int upper = 0;
  int lower = 0;
};
JacobianBand band_of(const CscPattern& p);

// Curtis-Powell-Reid: colours columns so that no two columns of one colour share a row, greedily
// in column order. Then J times the sum of one colour's unit vectors holds each of those
// columns' entries in its own rows. Returns the colour of each column; `count` gets the number
// of colours (2 for a chain, the largest loop's state count for loops side by side, n if dense).
std::vector<int> colour_columns(const CscPattern& p, int& count);

}  // namespace blocksim::sim
