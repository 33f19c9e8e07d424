#include "blocksim/blocks/builtin.hpp"

#include "blocksim/blocks/abs.hpp"
#include "blocksim/blocks/backlash.hpp"
#include "blocksim/blocks/ball_screw_actuator.hpp"
#include "blocksim/blocks/clock.hpp"
#include "blocksim/blocks/constant.hpp"
#include "blocksim/blocks/coulomb_viscous_friction.hpp"
#include "blocksim/blocks/dead_zone.hpp"
#include "blocksim/blocks/delay_robust_smc.hpp"
#include "blocksim/blocks/demux.hpp"
#include "blocksim/blocks/derivative.hpp"
#include "blocksim/blocks/discrete_integrator.hpp"
#include "blocksim/blocks/discrete_state_space.hpp"
#include "blocksim/blocks/discrete_transfer_function.hpp"
#include "blocksim/blocks/disturbance_source.hpp"
#include "blocksim/blocks/fcn.hpp"
#include "blocksim/blocks/from_table.hpp"
#include "blocksim/blocks/gain.hpp"
#include "blocksim/blocks/hit_crossing.hpp"
#include "blocksim/blocks/integrator.hpp"
#include "blocksim/blocks/logical_operator.hpp"
#include "blocksim/blocks/lookup_1d.hpp"
#include "blocksim/blocks/lookup_2d.hpp"
#include "blocksim/blocks/memory.hpp"
#include "blocksim/blocks/min_max.hpp"
#include "blocksim/blocks/multiport_switch.hpp"
#include "blocksim/blocks/mux.hpp"
#include "blocksim/blocks/output_predictor.hpp"
#include "blocksim/blocks/pid.hpp"
#include "blocksim/blocks/polynomial.hpp"
#include "blocksim/blocks/product.hpp"
#include "blocksim/blocks/pulse.hpp"
#include "blocksim/blocks/quadratic_map.hpp"
#include "blocksim/blocks/quantizer.hpp"
#include "blocksim/blocks/ramp.hpp"
#include "blocksim/blocks/rate_limiter.hpp"
#include "blocksim/blocks/recorder.hpp"
#include "blocksim/blocks/relational_operator.hpp"
#include "blocksim/blocks/relay.hpp"
#include "blocksim/blocks/saturation.hpp"
#include "blocksim/blocks/sign.hpp"
#include "blocksim/blocks/sine.hpp"
#include "blocksim/blocks/sliding_mode_controller.hpp"
#include "blocksim/blocks/state_space.hpp"
#include "blocksim/blocks/step.hpp"
#include "blocksim/blocks/step_info.hpp"
#include "blocksim/blocks/sum.hpp"
#include "blocksim/blocks/switch.hpp"
#include "blocksim/blocks/time_table.hpp"
#include "blocksim/blocks/to_file.hpp"
#include "blocksim/blocks/transfer_function.hpp"
#include "blocksim/blocks/transport_delay.hpp"
#include "blocksim/blocks/unit_delay.hpp"
#include "blocksim/blocks/variable_transport_delay.hpp"
#include "blocksim/blocks/zero_order_hold.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/subsystem.hpp"

namespace blocksim {

void register_builtin_blocks(Registry& r) {
  r.add<Constant>();
  r.add<Step>();
  r.add<Gain>();
  r.add<Sum>();
  r.add<Integrator>();
  r.add<HitCrossing>();
  r.add<Ramp>();
  r.add<Sine>();
  r.add<Pulse>();
  r.add<TimeTable>();
  r.add<Product>();
  r.add<Saturation>();
  r.add<DeadZone>();
  r.add<Abs>();
  r.add<Sign>();
  r.add<Derivative>();
  r.add<Mux>();
  r.add<Demux>();
  r.add<ZeroOrderHold>();
  r.add<UnitDelay>();
  r.add<Recorder>();
  r.add<TransferFunction>();
  r.add<StateSpace>();
  r.add<Pid>();
  r.add<TransportDelay>();
  r.add<OutputPredictor>();
  r.add<QuadraticMap>();
  r.add<Polynomial>();
  r.add<BallScrewActuator>();
  r.add<DisturbanceSource>();
  r.add<SlidingModeController>();
  r.add<DelayRobustSMC>();
  r.add<StepInfo>();
  r.add<Lookup1D>();
  r.add<Lookup2D>();
  r.add<DiscreteTransferFunction>();
  r.add<DiscreteStateSpace>();
  r.add<DiscreteIntegrator>();
  r.add<Fcn>();
  r.add<VariableTransportDelay>();
  r.add<FromTable>();
  r.add<ToFile>();
  r.add<Switch>();
  r.add<Relay>();
  r.add<RateLimiter>();
  r.add<RelationalOperator>();
  r.add<LogicalOperator>();
  r.add<MinMax>();
  r.add<Clock>();
  r.add<CoulombViscousFriction>();
  r.add<Quantizer>();
  r.add<MultiportSwitch>();
  r.add<Backlash>();
  r.add<Memory>();
  register_simulink_aliases(r);  // after every type: an alias needs its type
}

Registry& default_registry() {
  static Registry* registry = [] {
    auto* r = new Registry;  // never destroyed: plugins' blocks may outlive static destruction
    add_structure_types(*r);
    register_builtin_blocks(*r);
    return r;
  }();
  return *registry;
}

}  // namespace blocksim
