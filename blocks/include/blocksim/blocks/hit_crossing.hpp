// HitCrossing: detects u crossing `level` (located by the solver's root finder, not read off
// the output grid) and counts the crossings.
//
//   g = u - level;   on each crossing in `direction`: count += 1, t_last = t
//
// Partials: none (the outputs are discrete states): an empty pattern.
//
// | ports   | inputs: u; outputs: count, t_last (no feedthrough)                        |
// | params  | level = 0; direction: "rising" / "falling" / "either" = "either"          |
// | states  | discrete: count, t_last (NaN-free: 0 until the first crossing)            |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class HitCrossing : public Block {
 public:
  static constexpr const char* kType = "HitCrossing";
  static constexpr const char* kDoc = "Locates and counts crossings of u through a level.";
  struct Params {
    double level = 0.0;
    std::string direction = "either";
  };
  static const ParamTable<Params>& param_table();
  explicit HitCrossing(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;

 private:
  double level_;
};

// "rising" / "falling" / "either" as a Crossing; throws ParamError naming `param`.
Crossing parse_crossing(const std::string& text, const std::string& param);

}  // namespace blocksim
