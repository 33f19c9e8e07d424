// DelayWork: the per-run history of the transport delays (TransportDelay,
// VariableTransportDelay); internal to the block library.
//
// The input is recorded at accepted steps. A jump of the input at t_e (two points at t_e, see
// DelayLine) is kept in `jumps` until the delay releases it at the output (a time event at
// t_e + delay for a fixed delay, a zero crossing of t - d(t) - t_e for a variable one); until
// then lookups at or past t_e read the pre-jump value. The start t0 is such a jump too: the
// output switches from `initial` to u(t0) when it is released.
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "blocksim/blocks/delay_line.hpp"
#include "blocksim/context.hpp"

namespace blocksim::support {

struct DelayWork : Work {
  explicit DelayWork(int width) : line(width) {}
  DelayLine line;
  std::deque<double> jumps;  // input jump times not yet released at the output
  double released = -std::numeric_limits<double>::infinity();  // the last jump released
  double t0 = 0.0;

  // [line..., number of jumps, jumps..., released, t0]
  bool save(std::vector<double>& out) const override {
    line.save(out);
    out.push_back(static_cast<double>(jumps.size()));
    out.insert(out.end(), jumps.begin(), jumps.end());
    out.push_back(released);
    out.push_back(t0);
    return true;
  }
  bool restore(const double* data, std::size_t n) override {
    std::size_t pos = 0;
    if (!line.restore(data, n, pos) || pos == n) return false;
    const double count = data[pos++];
    if (!(count >= 0 && count == std::floor(count) && count + 2 == double(n - pos))) return false;
    const auto k = static_cast<std::size_t>(count);
    for (std::size_t i = 0; i < k; ++i)
      if (!std::isfinite(data[pos + i])) return false;
    jumps.assign(data + pos, data + pos + k);
    released = data[pos + k];
    t0 = data[pos + k + 1];
    return !std::isnan(released) && released < std::numeric_limits<double>::infinity() &&
           std::isfinite(t0);
  }

  // Records u (width elements) at an accepted point t; keeps the history from t_keep on.
  void record(double t, const double* u, int width, double t_keep) {
    if (line.empty()) {
      t0 = t;
      line.push(t, u);
      jumps.push_back(t);  // the output switches from `initial` to u(t0) when released
      return;
    }
    if (t == line.back_time()) {  // called again after an event
      // Always split the history here, so that slopes are estimated on each side of a kink.
      const bool jumped = !std::equal(u, u + width, line.back_value());
      line.push(t, u);
      if (jumped && (jumps.empty() || jumps.back() != t)) jumps.push_back(t);
      return;
    }
    line.push(t, u);
    line.prune(t_keep);
  }

  // The delayed value at lookup time tq (width elements); when slope is not null, also its
  // derivative with respect to tq (0 where the output is held; slope may be y, then it holds
  // the slope). Returns false where the output is held (initial before the start, the pre-jump
  // value of an unreleased jump).
  bool lookup(double tq, bool cubic, double initial, int width, double* y,
              double* slope = nullptr) const {
    if (line.empty() || tq < t0 || (!jumps.empty() && jumps.front() == t0 && tq >= t0)) {
      std::fill(y, y + width, initial);  // before the first value arrives
    } else if (!jumps.empty() && tq >= jumps.front()) {
      line.left_value(jumps.front(), y);  // hold until the jump is released
    } else {
      line.value(tq, cubic, y, slope);
      return true;
    }
    if (slope) std::fill(slope, slope + width, 0.0);
    return false;
  }
};

}  // namespace blocksim::support
