// The structure of the Jacobian df/dx of a compiled model (internal to the simulator), from
// what blocks declare: each block's derivatives depend on all its continuous states and all
// its inputs, each output on all the block's states and the inputs it feeds through. Composed
// along the evaluation order in time linear in the size of the model. Conservative: every
// entry that can be nonzero is inside.
#pragma once

#include "blocksim/model.hpp"

namespace blocksim::sim {

// Row i of df/dx has its entries in columns [i - lower, i + upper].
struct JacobianBand {
  int upper = 0;
  int lower = 0;
};

// The band, from interval hulls of the state indices each signal depends on.
JacobianBand jacobian_band(const Model& model);

}  // namespace blocksim::sim
