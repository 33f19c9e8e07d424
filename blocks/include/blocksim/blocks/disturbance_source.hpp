// DisturbanceSource: a test disturbance (load change, torque ripple, sensor noise) that is 0
// before `onset` and, with tau = t - onset >= 0, depending on `kind`:
//
//   step:   y = amplitude
//   pulse:  y = amplitude while (tau mod period) < duty * period, else 0 (starts high)
//   ramp:   y = amplitude * tau               (amplitude is the slope, in units per second)
//   sine:   y = amplitude * sin(2 pi frequency tau + phase)
//   noise:  y = amplitude * n(bandwidth * t)   (n: smooth standard-normal noise, below)
//
// Every discontinuity (the onset; the edges of a pulse at onset + k period and
// onset + (k + duty) period, computed from an integer k so that they do not drift) is a time
// event: the solver stops exactly there and a discrete state, the number of edges passed, is
// switched in the handler, so trial evaluations never see the new value early. Values are
// right-continuous: at an edge the output already has its new value. When the run starts after
// the onset, the edge count is set from the start time.
//
// Noise: a pure function of t (and `seed`), so runs are reproducible whatever order or number of
// evaluations the solver makes. With s = bandwidth * t, k = floor(s), u = s - k,
//
//   n(s) = sum_{i=0..3} B_i(u) v_{k-1+i} / sqrt(sum_{i=0..3} B_i(u)^2)
//
// where B_i are the uniform cubic B-spline basis functions and v_j are independent standard
// normals (Box-Muller on two splitmix64 hashes of (seed, j)), one per knot t = j / bandwidth. The
// normalisation makes n(s) exactly N(0, 1) at every instant (amplitude is the standard deviation)
// and n is twice continuously differentiable. Values more than 4 knots apart are independent;
// the spectrum is flat at low frequencies and is 3 dB down at about 0.23 * bandwidth. The block
// limits the solver step to 1 / bandwidth so that no knot interval is stepped over.
//
// | ports   | outputs: y                                                                |
// | params  | kind = "step" (step/pulse/ramp/sine/noise); onset = 1 s; amplitude = 1;   |
// |         | period = 1 s, duty = 0.5 (pulse); frequency = 1 Hz, phase = 0 rad (sine); |
// |         | bandwidth = 10 Hz, seed = 0 (noise)                                       |
// | states  | discrete: number of edges passed (0 before the onset)                     |
#pragma once

#include <cstdint>
#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// The noise of DisturbanceSource: the standard normal value at knot k, and the smooth
// interpolation n(s) between knots (s in knot units). Pure functions of their arguments.
double noise_knot(std::uint64_t seed, std::int64_t k);
double smooth_noise(std::uint64_t seed, double s);

class DisturbanceSource : public Block {
 public:
  static constexpr const char* kType = "DisturbanceSource";
  static constexpr const char* kDoc =
      "Disturbance from `onset` on: step, pulse, ramp, sine or seeded smooth noise.";
  struct Params {
    std::string kind = "step";
    double onset = 1.0;
    double amplitude = 1.0;
    double period = 1.0;
    double duty = 0.5;
    double frequency = 1.0;
    double phase = 0.0;
    double bandwidth = 10.0;
    int seed = 0;
  };
  enum class Kind { Step, Pulse, Ramp, Sine, Noise };

  static const ParamTable<Params>& param_table();
  explicit DisturbanceSource(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

  // Time of edge n (n = 0: the onset), kInfinity when there is none.
  double edge_time(double n) const;

 private:
  Params p_;
  Kind kind_;
};

}  // namespace blocksim
