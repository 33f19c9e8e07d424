// Recorder: a probe, y = u. Connect a signal to it and log "rec.y" (the engine logs output
// ports, e.g. SimOptions::log = {"rec.y"} or {"rec"}), to record a signal under a name of your
// choice or to mark the signals of interest in a large diagram.
//
// Partials: dy/du = 1 (the diagonal).
//
// | ports   | inputs: u (width); outputs: y (width) = u   |
// | params  | width = 1                                    |
// | states  | none                                         |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Recorder : public Block {
 public:
  static constexpr const char* kType = "Recorder";
  static constexpr const char* kDoc = "Probe: y = u; log \"<name>.y\" to record the signal.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Recorder(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  int width_;
};

}  // namespace blocksim
