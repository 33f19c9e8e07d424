// Linearisation of diagrams with sample-time blocks, or at a sample time (internal; the maths in
// blocksim/linearize.hpp, the code in linearize_sampled.cpp).
#pragma once

#include <cstddef>
#include <vector>

#include "blocksim/model.hpp"

namespace blocksim::sim {

// The blocks with sample times (periodic updates), in model order. Blocks with discrete states
// but no sample time (the modes of a Saturation, a Switch) are not among them: their states
// are held.
std::vector<int> sampled_blocks(const Model& m);

// What the sampled linearisation adds to the dense model at most: the sampled blocks' discrete
// states, and for its continuous part one input per sampled output element and one output per
// sampled input and output element.
struct SampledSize {
  std::size_t states = 0, inputs = 0, outputs = 0;
};
SampledSize sampled_size(const Model& m);

}  // namespace blocksim::sim
