#include "blocksim/subsystem.hpp"

#include "blocksim/diagram.hpp"
#include "blocksim/registry.hpp"

namespace blocksim {

void FlattenedBlock::calc_output(const Context&, int, double*) const {
  throw Error("internal: a subsystem port block was evaluated; models must be flattened");
}

const ParamTable<Inport::Params>& Inport::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}
Inport::Inport(const Params& p) { add_output("y", p.width); }

const ParamTable<Outport::Params>& Outport::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}
Outport::Outport(const Params& p) { add_input("u", p.width); }

Subsystem::Subsystem(const Diagram& inner) {
  for (const auto& name : inner.inports())
    add_input(name, inner.entry(name).block->outputs()[0].width);
  for (const auto& name : inner.outports())
    add_output(name, inner.entry(name).block->inputs()[0].width, Feedthrough::all());
}

void add_structure_types(Registry& registry) {
  registry.add<Inport>();
  registry.add<Outport>();
}

}  // namespace blocksim
