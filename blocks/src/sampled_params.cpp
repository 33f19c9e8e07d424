#include "blocksim/blocks/sampled_params.hpp"

namespace blocksim {

ParamTable<SampledParams> sampled_param_table(const char* initial_doc) {
  using P = SampledParams;
  return ParamTable<P>()
      .number("sample_time", &P::sample_time, "s", "sampling period", check::positive())
      .required()
      .number("offset", &P::offset, "s", "time of the first hit", check::nonnegative())
      .number("initial", &P::initial, "", initial_doc)
      .integer("width", &P::width, "", "signal width", check::width());
}

}  // namespace blocksim
