// Clock: y = t, the simulation time.
//
// No inputs, states or events: the output is a function of time alone (continuous, so no time
// event is needed), and nothing it computes depends on a state or an input.
//
// Partials: none (y depends on t only): an empty pattern.
//
// | ports   | outputs: y (no inputs)          |
// | params  | none                             |
// | states  | none                             |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Clock : public Block {
 public:
  static constexpr const char* kType = "Clock";
  static constexpr const char* kDoc = "Clock: y = t, the simulation time.";
  struct Params {};
  static const ParamTable<Params>& param_table();
  explicit Clock(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
};

}  // namespace blocksim
