#include "blocksim/blocks/disturbance_source.hpp"

#include <algorithm>
#include <cmath>

namespace blocksim {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// splitmix64's finaliser: a bijection of 64-bit words with good avalanche.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A double in the open interval (0, 1) from the top 53 bits.
double open_unit(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53; }

DisturbanceSource::Kind parse_kind(const std::string& s) {
  if (s == "step") return DisturbanceSource::Kind::Step;
  if (s == "pulse") return DisturbanceSource::Kind::Pulse;
  if (s == "ramp") return DisturbanceSource::Kind::Ramp;
  if (s == "sine") return DisturbanceSource::Kind::Sine;
  return DisturbanceSource::Kind::Noise;  // the table admits nothing else
}

ParamCheck open_unit_interval() {
  ParamCheck c = check::range(0.0, 1.0);
  c.lo_open = c.hi_open = true;
  return c;
}

}  // namespace

double noise_knot(std::uint64_t seed, std::int64_t k) {
  const std::uint64_t key = mix64(seed ^ 0x5851F42D4C957F2Dull);
  const std::uint64_t c = static_cast<std::uint64_t>(k) << 1;
  const double u1 = open_unit(mix64(key ^ mix64(c)));
  const double u2 = open_unit(mix64(key ^ mix64(c | 1u)));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);  // Box-Muller
}

double smooth_noise(std::uint64_t seed, double s) {
  const double kf = std::floor(s);
  const double u = s - kf, v = 1.0 - u;
  const auto k = static_cast<std::int64_t>(kf);
  const double u2 = u * u, u3 = u2 * u;
  const double b[4] = {v * v * v / 6.0, (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0,
                       (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0, u3 / 6.0};
  double sum = 0.0, norm2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    sum += b[i] * noise_knot(seed, k - 1 + i);
    norm2 += b[i] * b[i];
  }
  return sum / std::sqrt(norm2);
}

const ParamTable<DisturbanceSource::Params>& DisturbanceSource::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("kind", &Params::kind, "waveform",
                  check::one_of({"step", "pulse", "ramp", "sine", "noise"}))
          .number("onset", &Params::onset, "s", "time the disturbance starts (0 before)")
          .number("amplitude", &Params::amplitude, "",
                  "level (step, pulse), slope per second (ramp), peak (sine), std (noise)")
          .number("period", &Params::period, "s", "pulse period", check::positive())
          .number("duty", &Params::duty, "", "pulse: fraction of the period at the high level",
                  open_unit_interval())
          .number("frequency", &Params::frequency, "Hz", "sine frequency", check::nonnegative())
          .number("phase", &Params::phase, "rad", "sine phase at the onset")
          .number("bandwidth", &Params::bandwidth, "Hz",
                  "noise knot rate (knots at t = k / bandwidth; -3 dB near 0.23 bandwidth)",
                  check::positive())
          .integer("seed", &Params::seed, "", "noise seed: the same seed gives the same signal",
                   check::at_least(0));
  return t;
}

DisturbanceSource::DisturbanceSource(const Params& p) : p_(p), kind_(parse_kind(p.kind)) {
  add_output("y", 1, Feedthrough::none());
  add_discrete_states({0.0});
  if (kind_ == Kind::Noise) limit_step(1.0 / p.bandwidth);
}

double DisturbanceSource::edge_time(double n) const {
  if (kind_ != Kind::Pulse) return n == 0.0 ? p_.onset : kInfinity;
  const double k = std::floor(n / 2.0);
  const bool falling = n - 2.0 * k != 0.0;
  return p_.onset + k * p_.period + (falling ? p_.duty * p_.period : 0.0);
}

void DisturbanceSource::calc_output(const Context& ctx, int, double* y) const {
  const double n = ctx.xd()[0];
  if (n == 0.0) {
    y[0] = 0.0;
    return;
  }
  const double t = ctx.time(), tau = t - p_.onset;
  switch (kind_) {
    case Kind::Step:
      y[0] = p_.amplitude;
      break;
    case Kind::Pulse:  // edge n - 1 was the last one passed: even edges rise, odd edges fall
      y[0] = std::fmod(n - 1.0, 2.0) == 0.0 ? p_.amplitude : 0.0;
      break;
    case Kind::Ramp:
      y[0] = p_.amplitude * tau;
      break;
    case Kind::Sine:
      y[0] = p_.amplitude * std::sin(kTwoPi * p_.frequency * tau + p_.phase);
      break;
    case Kind::Noise:
      y[0] = p_.amplitude * smooth_noise(static_cast<std::uint64_t>(p_.seed), p_.bandwidth * t);
      break;
  }
}

void DisturbanceSource::initialize(EventContext& ctx) const {
  const double t0 = ctx.time();
  double n = 0.0;
  if (kind_ == Kind::Pulse && t0 > p_.onset)
    n = 2.0 * std::max(0.0, std::floor((t0 - p_.onset) / p_.period) - 1.0);
  while (edge_time(n) <= t0) n += 1.0;
  ctx.xd_mut()[0] = n;
}

double DisturbanceSource::next_time_event(const Context& ctx) const {
  return edge_time(ctx.xd()[0]);
}

void DisturbanceSource::on_time_event(EventContext& ctx) const { ctx.xd_mut()[0] += 1.0; }

}  // namespace blocksim
