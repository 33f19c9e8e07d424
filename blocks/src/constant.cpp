#include "blocksim/blocks/constant.hpp"

#include <algorithm>

namespace blocksim {

const ParamTable<Constant::Params>& Constant::param_table() {
  static const auto t = ParamTable<Params>().vector("value", &Params::value, "", "output value");
  return t;
}

Constant::Constant(const Params& p) : value_(p.value) {
  declare_no_time_events();
  if (value_.empty()) throw ParamError("value", "must have at least one element");
  add_output("y", static_cast<int>(value_.size()), Feedthrough::none());
}

void Constant::calc_output(const Context&, int, double* y) const {
  std::copy(value_.begin(), value_.end(), y);
}

}  // namespace blocksim
