// Sizes the engine refuses before the work they would cost, so that a mistyped or hostile file
// gets a located error instead of exhausting memory. Each limit is checked where the allocation
// it protects is made. Others sit beside the code they protect: kMaxSubsystemDepth (diagram.hpp),
// kMaxTrimEntries (trim.hpp), LoadLimits (diagram_file.hpp: blocks, instances, file bytes).
#pragma once

#include <cstddef>

namespace blocksim {

// Elements of one port: Block::add_input/add_output refuse wider ports, and every block's
// "width" parameter is checked against it (check::width()) before the block allocates.
inline constexpr int kMaxPortWidth = 1'000'000;

// Elements one block declares: the widths of its ports, its states, discrete states, zero
// crossings and declared Jacobian entries together (a Sum of 64 inputs of width 1e6 would
// otherwise declare 64e6 partials).
inline constexpr long kMaxBlockElements = 10'000'000;

// Elements of a whole model: checked when it compiles on its signal, state and zero-crossing
// elements, before any buffer exists (160 MB per buffer of doubles; CVODE keeps some fifteen
// vectors of the states), and while a file loads on the blocks' declared elements (after each
// block, LoadLimits::max_elements), which bounds the memory a small file can claim.
inline constexpr long kMaxModelElements = 20'000'000;

// Entries of a dense matrix the engine builds: the linear model of linearize()
// ((states + outputs) x (states + inputs), about 4000 states, 128 MB) and a dense or band Newton
// matrix of the solver. Larger requests are refused before any work.
inline constexpr std::size_t kMaxLinearEntries = 16'000'000;

}  // namespace blocksim
