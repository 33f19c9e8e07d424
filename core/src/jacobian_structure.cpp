#include "jacobian_structure.hpp"

#include <algorithm>

namespace blocksim::sim {

CscPattern pattern_from_rows(int n, const std::vector<int>& row_start,
                             const std::vector<int>& cols) {
  CscPattern p;
  p.n = n;
  // Counting sort by column (rows come out ascending within each column); the diagonal is added
  // where a row does not have it.
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0);
  std::vector<char> has_diag(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i)
    for (int k = row_start[i]; k < row_start[i + 1]; ++k) {
      ++count[cols[k] + 1];
      if (cols[k] == i) has_diag[i] = 1;
    }
  for (int i = 0; i < n; ++i)
    if (!has_diag[i]) ++count[i + 1];
  for (int j = 0; j < n; ++j) count[j + 1] += count[j];
  p.col_start = count;
  p.row.assign(static_cast<std::size_t>(count[n]), 0);
  std::vector<int> next(count.begin(), count.end() - 1);
  for (int i = 0; i < n; ++i) {
    for (int k = row_start[i]; k < row_start[i + 1]; ++k) p.row[next[cols[k]]++] = i;
    if (!has_diag[i]) p.row[next[i]++] = i;
  }
  return p;
}

JacobianBand band_of(const CscPattern& p) {
  JacobianBand b;
  for (int j = 0; j < p.n; ++j)
    for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) {
      b.upper = std::max(b.upper, j - p.row[k]);
      b.lower = std::max(b.lower, p.row[k] - j);
    }
  return b;
}

std::vector<int> colour_columns(const CscPattern& p, int& count) {
  const int n = p.n;
  // Rows -> columns (the transpose), to find the columns that share a row with column j.
  std::vector<int> row_start(static_cast<std::size_t>(n) + 1, 0), cols(p.row.size());
  for (int r : p.row) ++row_start[r + 1];
  for (int i = 0; i < n; ++i) row_start[i + 1] += row_start[i];
  std::vector<int> next(row_start.begin(), row_start.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) cols[next[p.row[k]]++] = j;

  std::vector<int> colour(static_cast<std::size_t>(n), -1);
  std::vector<int> forbidden_for(static_cast<std::size_t>(n) + 1, -1);  // colour -> column
  count = 0;
  for (int j = 0; j < n; ++j) {
    for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) {
      const int r = p.row[k];
      for (int m = row_start[r]; m < row_start[r + 1]; ++m)
        if (colour[cols[m]] >= 0) forbidden_for[colour[cols[m]]] = j;
    }
    int c = 0;
    while (forbidden_for[c] == j) ++c;
    colour[j] = c;
    count = std::max(count, c + 1);
  }
  return colour;
}

}  // namespace blocksim::sim
