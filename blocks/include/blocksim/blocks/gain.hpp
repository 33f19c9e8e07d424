// Gain: y = k u (scalar k, element-wise over `width`) or y = K u (matrix K, width = columns).
//
// Partials: dy_i/du_i = k (scalar k: the diagonal); dy_i/du_j = K_ij (matrix K: only its
// nonzero entries are declared).
//
// | ports   | inputs: u (width or cols(K)); outputs: y (width or rows(K)) |
// | params  | k: matrix, default [[1]]; width: integer = 1 (scalar k only) |
// | states  | none                                                         |
#pragma once

#include <Eigen/Dense>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Gain : public Block {
 public:
  static constexpr const char* kType = "Gain";
  static constexpr const char* kDoc = "Gain: y = k u (scalar) or y = K u (matrix).";
  struct Params {
    Eigen::MatrixXd k = Eigen::MatrixXd::Ones(1, 1);
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Gain(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  Eigen::MatrixXd k_;
  bool scalar_;
  int width_;
};

}  // namespace blocksim
