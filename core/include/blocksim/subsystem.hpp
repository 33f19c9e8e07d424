// Diagram structure, part of the engine (not of the block library): Inport and Outport mark a
// diagram's external ports; Subsystem wraps a diagram as a block. All three vanish when the model
// is compiled (flattening), so their calc methods are never called. The engine recognises them by
// type (dynamic_cast), never by type name.
//
// Inport   | outputs: y (width)        | params: width
// Outport  | inputs:  u (width)        | params: width
// Subsystem| inputs: one per Inport, outputs: one per Outport, named after those blocks
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Diagram;
class Registry;

// Shared by blocks that the compiler removes; calling them is a logic error.
class FlattenedBlock : public Block {
 public:
  void calc_output(const Context&, int, double*) const override;
};

class Inport : public FlattenedBlock {
 public:
  static constexpr const char* kType = "Inport";
  static constexpr const char* kDoc = "External input of a subsystem diagram.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Inport(const Params& p);
};

class Outport : public FlattenedBlock {
 public:
  static constexpr const char* kType = "Outport";
  static constexpr const char* kDoc = "External output of a subsystem diagram.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Outport(const Params& p);
};

class Subsystem : public FlattenedBlock {
 public:
  static constexpr const char* kType = "Subsystem";  // its "type" in diagram files
  explicit Subsystem(const Diagram& inner);
};

// Registers Inport and Outport, the types every registry needs for subsystems.
void add_structure_types(Registry& registry);

}  // namespace blocksim
