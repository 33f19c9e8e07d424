// Simulink's names for blocks blocksim also has, so that users coming from Simulink (and
// diagrams converted from .slx files, which carry Simulink's BlockType names) find them. Loading
// a file that uses one notes blocksim's own name; saved diagrams use that.
#include "blocksim/blocks/builtin.hpp"
#include "blocksim/registry.hpp"

namespace blocksim {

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
}

}  // namespace blocksim
