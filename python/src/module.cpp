#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "blocksim engine: diagrams, blocks, simulation (C++ core via pybind11)";
  using namespace blocksim::python;
  bind_errors(m);
  bind_snapshot(m);
  bind_result(m);
  bind_block(m);
  bind_diagram(m);
  bind_design(m);
  bind_registry(m);
  bind_ensemble(m);
  bind_analysis(m);
}
