// Simulator: the event loop over CVODE.
//
// Time events (steps, pulses, sample hits) become solver stop times, so they are hit exactly;
// zero crossings go to CVODE's root finder, then their handlers run and the solver is
// re-initialised. Output is logged at requested times from CVODE's dense output (and optionally
// at every internal step). A failing run throws SolverError carrying the partial result; a run
// stopped from outside (SimOptions::interrupt) throws Interrupted, a SolverError too.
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
