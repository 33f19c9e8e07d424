// Structures the runs of a model derive from the model alone, built by the first run that
// needs them and shared by the later ones (Model::run_cache()). A model is immutable, so they
// stay valid; Model::with_blocks gives its copy an empty cache. Runs of one model may start on
// several threads at once: the mutex covers the building.
#pragma once

#include <memory>
#include <mutex>

namespace blocksim::sim {

struct JacobianStructure;  // jacobian.hpp

struct RunCache {
  std::mutex mutex;
  std::shared_ptr<const JacobianStructure> jacobian[2];  // [all_outputs]
};

}  // namespace blocksim::sim
