// Sine: y = bias + amplitude sin(frequency t + phase).
//
// | ports   | outputs: y (width 1, no inputs)                                   |
// | params  | amplitude = 1, frequency [rad/s] = 1, phase [rad] = 0, bias = 0     |
// | states  | none                                                               |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Sine : public Block {
 public:
  static constexpr const char* kType = "Sine";
  static constexpr const char* kDoc = "Sine wave: y = bias + amplitude sin(frequency t + phase).";
  struct Params {
    double amplitude = 1.0;
    double frequency = 1.0;
    double phase = 0.0;
    double bias = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Sine(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;

 private:
  Params p_;
};

}  // namespace blocksim
