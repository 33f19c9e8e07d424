#include "blocksim/blocks/discrete_transfer_function.hpp"

#include "blocksim/blocks/transfer_function.hpp"

namespace blocksim {

const ParamTable<DiscreteTransferFunction::Params>& DiscreteTransferFunction::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("num", &Params::num, "", "numerator coefficients, descending powers of z")
          .vector("den", &Params::den, "", "denominator coefficients, descending powers of z")
          .number("sample_time", &Params::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &Params::offset, "s", "time of the first hit", check::nonnegative());
  return t;
}

DiscreteTransferFunction::DiscreteTransferFunction(const Params& p)
    : DiscreteLinear(realize_transfer_function(p.num, p.den, true), {}, p.sample_time, p.offset) {}

}  // namespace blocksim
