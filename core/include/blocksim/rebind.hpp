// Rebinding: the cases of a sweep on one loaded diagram, each with other values for some of its
// parameters, without reading, evaluating or compiling the diagram again.
//
// A Rebinder is built once per list of targets: diagram parameters ("Kp") and parameters of
// top-level blocks ("pid.kp"), with the semantics of `--set`. For a case it re-creates only the
// blocks whose parameters change: those a target names, and those whose parameters use a changed
// diagram parameter (DiagramFile::parameter_uses, recorded by the loader). When the new blocks
// keep their interface, the compiled model is shared with them swapped in (Model::with_blocks);
// when one does not (a TransferFunction of another order, another width) that case alone
// compiles the changed diagram. Diagram parameters that a subsystem instance or the simulation
// settings use make every case load the document again (the loader's semantics at its cost).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/model.hpp"

namespace blocksim {

class Rebinder {
 public:
  // `base` must have been compiled (base.model); diagram-parameter targets need base.source.
  // `extend` adds blocks to every diagram the cases run (measurement probes): to base now, and
  // to each document loaded again. Throws ParamError for targets that cannot be set (unknown
  // names, subsystem blocks).
  Rebinder(DiagramFile base, std::vector<std::string> targets,
           const Registry& registry = default_registry(),
           std::function<void(Diagram&)> extend = {});

  struct Case {
    std::shared_ptr<const Model> model;
    SimOptions options;
    bool recompiled = false;  // the case changed the structure (or reloaded the document)
  };
  // values[j] is the value of targets()[j] (a number, an array, or an expression string over
  // the diagram parameters). Throws ParamError/DiagramError for values the diagram refuses.
  // Thread-safe: cases may be bound concurrently.
  Case bind(const std::vector<Json>& values) const;

  const std::vector<std::string>& targets() const { return targets_; }
  const DiagramFile& base() const { return base_; }
  // True when every case loads the document again (see above).
  bool reloads() const { return reload_; }

 private:
  struct Dependent {  // a top-level block whose parameters use a swept diagram parameter
    std::string name;
    const BlockType* type;
    Json given;  // its "params" as written in the document
  };
  DiagramFile base_;
  std::vector<std::string> targets_;
  const Registry& registry_;
  std::function<void(Diagram&)> extend_;
  bool reload_ = false;
  bool any_diagram_target_ = false;
  std::vector<std::string> reloaded_settings_;  // settings that use a swept parameter
  std::vector<Dependent> dependents_;
};

}  // namespace blocksim
