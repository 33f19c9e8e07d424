// Simulator: the event loop over CVODE.
//
// Time events (steps, pulses, sample hits) become solver stop times, so they are hit exactly;
// zero crossings go to CVODE's root finder, then their handlers run and the solver is
// re-initialised. Output is logged at requested times from CVODE's dense output (and optionally
// at every internal step). A failing run throws SolverError carrying the partial result; a run
// stopped from outside (SimOptions::interrupt) throws Interrupted, a SolverError too.
//
// Order of operations at an event instant t (a stop time, a root CVODE located, or an event that
// another event's handler made due now):
//   1. Integrate to t. Grid points inside the step are logged from the dense output; the state
//      at t is taken, every output evaluated (a NaN is an error now), step hooks run.
//   2. With log_events, log the left limit: the values before any handler runs.
//   3. Evaluate every zero-crossing function (the values before the instant's handlers).
//   4. Fire the zero crossings CVODE found, in the model's crossing order; evaluate outputs.
//   5. In rounds until nothing is due (at most max_consecutive_events rounds):
//      a. run the time events due, in model order, then evaluate outputs;
//      b. run the sample hits due, block by block in evaluation order, evaluating outputs after
//         each. A block hit at this instant whose inputs changed since (a block sampled later
//         feeds it, or its own new output comes back around a loop) is hit again from its
//         states before the instant: every hit reads its inputs as they are after all the
//         instant's hits (the Simulink order), without ordering code in the blocks.
//   6. Fire the crossings that the jumps of 4-5 carried across zero (in their declared
//      direction; not those of a block whose handler just ran), evaluating outputs after each,
//      in rounds until none fires.
//   7. Guards: the chattering guard counts the instant.
//   8. With log_events, log the right limit; step hooks run again (a jump is two points at t).
//   9. Re-initialise CVODE at t (unless t = t_end, or only observers handled events: see
//      Model::quiet_events; their events leave the solution smooth).
//  10. Log t if it is an output-grid point (or every step is logged): the values after the
//      events, so logging is right-continuous.
// Steps 3-6 run only when a root was found or an event is due; a step without events instead
// feeds the stall guard. At t_start, blocks are initialised in evaluation order and 5 runs.
#pragma once

#include "blocksim/model.hpp"
#include "blocksim/result.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {

class Diagram;

// Runs `model`. Throws ParamError for bad options, SolverError (with the partial result) when
// the run fails, Interrupted (a SolverError) when options.interrupt stopped it.
Result simulate(const Model& model, const SimOptions& options);
Result simulate(const Diagram& diagram, const SimOptions& options);

}  // namespace blocksim
