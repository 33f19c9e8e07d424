// Parameters of the blocks that sample their input every sample_time from offset on
// (UnitDelay, ZeroOrderHold): one struct and one table for both.
#pragma once

#include "blocksim/params.hpp"

namespace blocksim {

struct SampledParams {
  double sample_time = 0.0;  // required, > 0
  double offset = 0.0;
  double initial = 0.0;
  int width = 1;
};

// The table; `initial_doc` says until when the block outputs `initial`.
ParamTable<SampledParams> sampled_param_table(const char* initial_doc);

}  // namespace blocksim
