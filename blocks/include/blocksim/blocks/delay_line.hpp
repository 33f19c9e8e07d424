// DelayLine: the recorded history of a signal, for blocks that look back in time.
//
// Points (t_i, u_i[, u'_i]) are appended at accepted solver steps. Two points at the same time
// mark a jump (pre- then post-event value); lookups are right-continuous there. Between points:
// cubic Hermite with the given slopes, or with slopes estimated from the neighbours on the same
// side of any jump (second-order accurate), or linear. Memory stays bounded: prune() drops
// points that no lookup can reach any more.
#pragma once

#include <deque>
#include <vector>

namespace blocksim {

class DelayLine {
 public:
  explicit DelayLine(int width) : width_(width) {}

  bool empty() const { return t_.empty(); }
  std::size_t size() const { return t_.size(); }
  double back_time() const { return t_.back(); }
  const double* back_value() const { return &v_[v_.size() - width_]; }

  // Appends a point; `slope` may be nullptr (then it is estimated). Times must not decrease.
  void push(double t, const double* value, const double* slope = nullptr);
  // Value at tq (clamped to the recorded range), right-continuous at jumps; when slope is not
  // null, also the interpolant's derivative with respect to tq (0 outside the range); slope may
  // be out (then it holds the slope).
  void value(double tq, bool cubic, double* out, double* slope = nullptr) const;
  // The value just before time tj (the pre-jump value when a jump is recorded at tj).
  void left_value(double tj, double* out) const;
  // Drops points older than t_keep, keeping the two before it that interpolation still needs.
  void prune(double t_keep);
  // Snapshots: appends [width, exact slopes, n, t..., values..., slopes...] to `out`; restore
  // reads that from data[pos...], advances pos, and returns false on anything else (a
  // different width, a count that does not fit, times that decrease, non-finite values).
  void save(std::vector<double>& out) const;
  bool restore(const double* data, std::size_t n, std::size_t& pos);

 private:
  double slope_at(std::size_t i, int k) const;
  double u(std::size_t i, int k) const { return v_[i * width_ + k]; }

  int width_;
  bool exact_slopes_ = true;
  std::deque<double> t_, v_, s_;
};

}  // namespace blocksim
