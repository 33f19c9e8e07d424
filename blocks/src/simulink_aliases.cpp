// Simulink's names for blocks blocksim also has, so that users coming from Simulink (and
// diagrams converted from .slx files, which carry Simulink's BlockType names) find them. Loading
// a file that uses one notes blocksim's own name, once per name; saved diagrams use that. Names
// that do not load (no such block, or another block's defaults) get hints naming the block meant.
#include "blocksim/blocks/builtin.hpp"
#include "blocksim/registry.hpp"

namespace blocksim {
namespace {
void register_simulink_hints(Registry& r);
}  // namespace

void register_simulink_aliases(Registry& r) {
  static const struct {
    const char* simulink;
    const char* type;
  } kAliases[] = {
      {"TransferFcn", "TransferFunction"},  // BlockType of "Transfer Fcn"
      {"Sin", "Sine"},                      // BlockType of "Sine Wave"
      {"SineWave", "Sine"},                 //
      {"DiscretePulseGenerator", "Pulse"},  // BlockType of "Pulse Generator"
      {"PulseGenerator", "Pulse"},          //
      {"Saturate", "Saturation"},           // BlockType of "Saturation"
      {"Signum", "Sign"},                   // BlockType of "Sign"
      {"PIDController", "PID"},             // "PID Controller" (a masked subsystem there)
      {"Polyval", "Polynomial"},            // BlockType of "Polynomial"
      {"HitCross", "HitCrossing"},          // BlockType of "Hit Crossing"
      {"ToWorkspace", "Recorder"},          // a probe whose signal is logged
      {"Scope", "Recorder"},                //
      {"FromWorkspace", "FromTable"},       // a signal from arrays or a file
      {"Lookup_n-D", "Lookup1D"},           // BlockType of "1-D Lookup Table"
      {"Lookup", "Lookup1D"},               // the older "Lookup Table"
      {"Lookup2", "Lookup2D"},              // the older "Lookup Table (2-D)"
      {"DiscreteTransferFcn", "DiscreteTransferFunction"},
      {"MATLABFcn", "Fcn"},
      {"Logic", "LogicalOperator"},  // BlockType of "Logical Operator"
      {"MultiPortSwitch", "MultiportSwitch"},
      {"CoulombicFriction", "CoulombViscousFriction"},  // "Coulomb & Viscous Friction"
      {"CoulombAndViscousFriction",
       "CoulombViscousFriction"},  // "Interpreted MATLAB Function": an expression
  };
  for (const auto& a : kAliases) r.alias(a.simulink, a.type);
  register_simulink_hints(r);
}

// Simulink's names that do not load here, each with the block a Simulink user means and why:
// blocks that work otherwise in blocksim (Goto/From, Terminator, Ground), library blocks that
// are another block with other defaults (Subtract is a Sum with "+-": an alias would add), and
// display names no type spelling matches. Display names that are a type's or alias's name with
// spaces ("Zero-Order Hold", "Transfer Fcn") need no row: Registry::unknown_type_hint finds them.
namespace {
void register_simulink_hints(Registry& r) {
  const std::string no_goto_from =
      "blocksim has no Goto/From blocks: a signal goes straight from its output to every input "
      "it feeds, listed in \"connections\" ({\"from\": \"a.y\", \"to\": [\"b.u\", \"c.u\"]}); "
      "Inport/Outport blocks carry signals into and out of a subsystem";
  const std::string delay =
      "Simulink's Delay (N samples) is UnitDelay here, one sample per block (chain N of them); a "
      "delay in continuous time is TransportDelay (VariableTransportDelay for a varying one)";
  const std::string no_noise =
      "no random-noise block yet (issue 29 brings them); the nearest is DisturbanceSource with "
      "\"kind\": \"noise\" (seeded smooth noise, knots at \"bandwidth\" per second)";
  const std::string inport =
      "Simulink's In1 is an Inport here: a subsystem's Inport blocks, in order, become its "
      "input ports, named after the blocks";
  const std::string outport =
      "Simulink's Out1 is an Outport here: a subsystem's Outport blocks, in order, become its "
      "output ports, named after the blocks";
  const std::string lookup1 = "Simulink's 1-D lookup table is Lookup1D here (Lookup2D for 2-D)";
  const std::string fcn =
      "a Fcn here: the expression of its input u (\"sin(u)\", \"exp(u)\", \"u^2\"), muParser "
      "syntax";
  const struct {
    const char* simulink;
    std::string hint;
  } kHints[] = {
      {"Goto", no_goto_from},
      {"From", no_goto_from},
      {"Goto Tag Visibility", no_goto_from},
      {"Delay", delay},
      {"Integer Delay", delay},
      {"Add", "Simulink's Add is a Sum here (\"signs\": \"++\", its default)"},
      {"Subtract",
       "Simulink's Subtract is a Sum with \"signs\": \"+-\" here (u1 - u2; Sum's default \"++\" "
       "adds)"},
      {"Divide",
       "Simulink's Divide is a Product with \"ops\": \"*/\" here (u1 / u2; Product's default "
       "\"**\" "
       "multiplies)"},
      {"Terminator", "blocksim needs no Terminator: an output may be left unconnected"},
      {"Ground",
       "blocksim has no Ground: every input must be driven; drive it with a Constant of "
       "\"value\": 0"},
      {"In1", inport},
      {"Out1", outport},
      {"To Workspace",
       "Simulink's To Workspace is Recorder here (log \"<name>.y\": the result holds it; the "
       "alias ToWorkspace loads as one), or ToFile to write a CSV file during the run"},
      {"From File", "Simulink's From File is FromTable here (a signal from arrays or a CSV file)"},
      {"Display",
       "blocksim has no Display: log the signal (a Recorder, or \"log\": [\"block.port\"]) and "
       "read it from the result"},
      {"Lookup Table", lookup1},
      {"1-D Lookup Table", lookup1},
      {"n-D Lookup Table", lookup1},
      {"2-D Lookup Table", "Simulink's 2-D Lookup Table is Lookup2D here"},
      {"Lookup Table (2-D)", "Simulink's Lookup Table (2-D) is Lookup2D here"},
      {"Discrete-Time Integrator",
       "Simulink's Discrete-Time Integrator is DiscreteIntegrator here"},
      {"Interpreted MATLAB Function", "Simulink's Interpreted MATLAB Function is " + fcn},
      {"MATLAB Function",
       "no MATLAB code runs here: a one-line expression of the input is a Fcn (muParser syntax), "
       "other code a custom block (docs/custom-blocks.md)"},
      {"Math Function", "Simulink's Math Function is " + fcn},
      {"Trigonometric Function", "Simulink's Trigonometric Function is " + fcn},
      {"Zero-Pole",
       "no Zero-Pole block: write it as a TransferFunction (num and den, the polynomials of the "
       "zeros and poles)"},
      {"Band-Limited White Noise", no_noise},
      {"Random Number", no_noise},
      {"Uniform Random Number", no_noise},
  };
  for (const auto& h : kHints) r.hint(h.simulink, h.hint);
}

}  // namespace

}  // namespace blocksim
