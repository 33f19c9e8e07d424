#include "blocksim/blocks/builtin.hpp"

#include "blocksim/blocks/constant.hpp"
#include "blocksim/blocks/gain.hpp"
#include "blocksim/blocks/hit_crossing.hpp"
#include "blocksim/blocks/integrator.hpp"
#include "blocksim/blocks/output_predictor.hpp"
#include "blocksim/blocks/pid.hpp"
#include "blocksim/blocks/state_space.hpp"
#include "blocksim/blocks/step.hpp"
#include "blocksim/blocks/subsystem.hpp"
#include "blocksim/blocks/sum.hpp"
#include "blocksim/blocks/transfer_function.hpp"
#include "blocksim/blocks/transport_delay.hpp"
#include "blocksim/registry.hpp"

namespace blocksim {

void register_builtin_blocks(Registry& r) {
  r.add<Inport>();
  r.add<Outport>();
  r.add<Constant>();
  r.add<Step>();
  r.add<Gain>();
  r.add<Sum>();
  r.add<Integrator>();
  r.add<HitCrossing>();
  r.add<TransferFunction>();
  r.add<StateSpace>();
  r.add<Pid>();
  r.add<TransportDelay>();
  r.add<OutputPredictor>();
}

}  // namespace blocksim
