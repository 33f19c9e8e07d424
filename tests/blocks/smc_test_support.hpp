// Helpers of the sliding-mode controller tests: the paper's inner-loop model as a plant built
// from core blocks, and a probe that evaluates a block's outputs at given inputs.
#pragma once

#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"

namespace smc_test {

// The PID-controlled inner loop of the DC-motor example (Section 3) as its second-order model
// (eq. 2): w_n = 188.32 rad/s, zeta = 0.114449 (69.6 % overshoot alone).
constexpr double kWn = 188.32, kZeta = 0.114449;

// y'' = w_n^2 (u + v - y) - 2 zeta w_n y' from Sum/Gain/Integrator blocks. Connect the control
// to "uv.u1" and a disturbance (or a zero Constant) to "uv.u2"; outputs "y.y" and "ydot.y".
inline void add_plant(blocksim::Diagram& d, double wn = kWn, double zeta = kZeta) {
  d.add("Sum", "uv", {{"signs", "++"}});
  d.add("Gain", "kin", {{"k", wn * wn}});
  d.add("Gain", "ky", {{"k", wn * wn}});
  d.add("Gain", "kd", {{"k", 2 * zeta * wn}});
  d.add("Sum", "acc", {{"signs", "+--"}});
  d.add("Integrator", "ydot");
  d.add("Integrator", "y");
  d.connect("uv.y", "kin.u");
  d.connect("kin.y", "acc.u1");
  d.connect("y.y", "ky.u");
  d.connect("ky.y", "acc.u2");
  d.connect("ydot.y", "kd.u");
  d.connect("kd.y", "acc.u3");
  d.connect("acc.y", "ydot.u");
  d.connect("ydot.y", "y.u");
}

// Evaluates the outputs of `block` at time t for the given scalar inputs (an input marked
// unconnected reads 0 and ctx.connected() is false), with its initial states, after initialize().
class Probe {
 public:
  Probe(const blocksim::Block& block, std::vector<double> inputs, std::vector<char> connected = {})
      : block_(block), signals_(std::move(inputs)) {
    const int n_in = static_cast<int>(block.inputs().size());
    signals_.resize(n_in + block.outputs().size(), 0.0);
    if (connected.empty()) connected.assign(n_in, 1);
    for (int i = 0; i < n_in; ++i) {
      slots_.input_offsets.push_back(i);
      slots_.input_widths.push_back(1);
      slots_.input_connected.push_back(connected[i]);
      if (!connected[i]) signals_[i] = 0.0;
    }
    for (std::size_t p = 0; p < block.outputs().size(); ++p)
      slots_.output_offsets.push_back(n_in + static_cast<int>(p));
    x_ = block.initial_states();
    xd_ = block.initial_discrete_states();
    x_.push_back(0.0);  // never empty, so data() is valid
    xd_.push_back(0.0);
    frame_.x = x_.data();
    frame_.xd = xd_.data();
    frame_.signals = signals_.data();
    frame_.work = &work_;
    bool changed = false;
    blocksim::EventContext ec(&frame_, &slots_, &changed);
    block.initialize(ec);
  }
  double output(const std::string& port, double t = 0.0) {
    frame_.t = t;
    const int p = block_.output_index(port);
    double y = 0.0;
    block_.calc_output(blocksim::Context(&frame_, &slots_), p, &y);
    return y;
  }
  std::vector<double>& xd() { return xd_; }

 private:
  const blocksim::Block& block_;
  std::vector<double> signals_, x_, xd_;
  blocksim::Work* work_ = nullptr;
  blocksim::Frame frame_;
  blocksim::BlockSlots slots_;
};

}  // namespace smc_test
