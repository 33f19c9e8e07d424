#include "blocksim/blocks/delay_line.hpp"

#include <algorithm>
#include <cmath>

namespace blocksim {

void DelayLine::push(double t, const double* value, const double* slope) {
  t_.push_back(t);
  v_.insert(v_.end(), value, value + width_);
  if (slope)
    s_.insert(s_.end(), slope, slope + width_);
  else {
    exact_slopes_ = false;
    s_.insert(s_.end(), width_, 0.0);
  }
}

// Slope at point i from its neighbours on the same side of any jump (t equal = a jump).
double DelayLine::slope_at(std::size_t i, int k) const {
  if (exact_slopes_) return s_[i * width_ + k];
  const std::size_t n = t_.size();
  const bool has_prev = i > 0 && t_[i - 1] < t_[i];
  const bool has_next = i + 1 < n && t_[i + 1] > t_[i];
  if (has_prev && has_next) {  // central: quadratic through three points
    const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
    const double d0 = (u(i, k) - u(i - 1, k)) / h0, d1 = (u(i + 1, k) - u(i, k)) / h1;
    return (h1 * d0 + h0 * d1) / (h0 + h1);
  }
  if (has_next) {  // one-sided forward, second order when a third point exists
    const double h1 = t_[i + 1] - t_[i];
    const double d1 = (u(i + 1, k) - u(i, k)) / h1;
    if (i + 2 < n && t_[i + 2] > t_[i + 1]) {
      const double h2 = t_[i + 2] - t_[i + 1];
      const double d2 = (u(i + 2, k) - u(i + 1, k)) / h2;
      return ((2 * h1 + h2) * d1 - h1 * d2) / (h1 + h2);
    }
    return d1;
  }
  if (has_prev) {  // one-sided backward
    const double h0 = t_[i] - t_[i - 1];
    const double d0 = (u(i, k) - u(i - 1, k)) / h0;
    if (i >= 2 && t_[i - 2] < t_[i - 1]) {
      const double hm = t_[i - 1] - t_[i - 2];
      const double dm = (u(i - 1, k) - u(i - 2, k)) / hm;
      return ((2 * h0 + hm) * d0 - h0 * dm) / (h0 + hm);
    }
    return d0;
  }
  return 0.0;
}

void DelayLine::value(double tq, bool cubic, double* out, double* slope) const {
  const std::size_t n = t_.size();
  // i: the last point with t_i <= tq (the post-jump point at a jump).
  const auto it = std::upper_bound(t_.begin(), t_.end(), tq);
  if (it == t_.begin() || it == t_.end()) {  // clamped to the first or last point
    const std::size_t i = it == t_.begin() ? 0 : n - 1;
    for (int k = 0; k < width_; ++k) out[k] = u(i, k);
    if (slope) std::fill(slope, slope + width_, 0.0);
    return;
  }
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (tq - t_[i]) / h;
  if (!cubic) {
    for (int k = 0; k < width_; ++k) {
      out[k] = u(i, k) + s * (u(i + 1, k) - u(i, k));
      if (slope) slope[k] = (u(i + 1, k) - u(i, k)) / h;
    }
    return;
  }
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  for (int k = 0; k < width_; ++k) {
    const double d0 = slope_at(i, k), d1 = slope_at(i + 1, k);
    // (h10 h) d0, not h10 (h d0): the order the shipped diagrams' bit-exact results depend on
    const double value = h00 * u(i, k) + h10 * h * d0 + h01 * u(i + 1, k) + h11 * h * d1;
    out[k] = value;
    if (slope)  // d/dtq of the Hermite basis, over h (after out: slope may be out)
      slope[k] = ((6 * s2 - 6 * s) * (u(i, k) - u(i + 1, k)) + (3 * s2 - 4 * s + 1) * h * d0 +
                  (3 * s2 - 2 * s) * h * d1) /
                 h;
  }
}

void DelayLine::left_value(double tj, double* out) const {
  const auto it = std::lower_bound(t_.begin(), t_.end(), tj);  // first point at or after tj
  if (it != t_.end() && *it == tj) {
    const std::size_t i = static_cast<std::size_t>(it - t_.begin());
    for (int k = 0; k < width_; ++k) out[k] = u(i, k);
    return;
  }
  value(tj, true, out);
}

void DelayLine::prune(double t_keep) {
  // Keep the last two points before t_keep (slopes of the first segment need them).
  std::size_t drop = 0;
  while (drop + 3 < t_.size() && t_[drop + 2] < t_keep) ++drop;
  if (drop == 0) return;
  t_.erase(t_.begin(), t_.begin() + static_cast<std::ptrdiff_t>(drop));
  const auto w = static_cast<std::ptrdiff_t>(drop) * width_;
  v_.erase(v_.begin(), v_.begin() + w);
  s_.erase(s_.begin(), s_.begin() + w);
}

void DelayLine::save(std::vector<double>& out) const {
  out.push_back(width_);
  out.push_back(exact_slopes_ ? 1.0 : 0.0);
  out.push_back(static_cast<double>(t_.size()));
  out.insert(out.end(), t_.begin(), t_.end());
  out.insert(out.end(), v_.begin(), v_.end());
  out.insert(out.end(), s_.begin(), s_.end());
}

bool DelayLine::restore(const double* data, std::size_t n, std::size_t& pos) {
  if (n - pos < 3 || data[pos] != width_) return false;
  const double exact = data[pos + 1], count = data[pos + 2];
  const auto w = static_cast<std::size_t>(width_);
  const double room = double(n - pos - 3) / double(1 + 2 * w);
  if ((exact != 0.0 && exact != 1.0) || !(count >= 0 && count <= room) ||
      count != std::floor(count))
    return false;
  const auto points = static_cast<std::size_t>(count);
  const double* p = data + pos + 3;
  for (std::size_t i = 0; i < points * (1 + 2 * w); ++i)
    if (!std::isfinite(p[i])) return false;
  for (std::size_t i = 1; i < points; ++i)
    if (p[i] < p[i - 1]) return false;
  exact_slopes_ = exact == 1.0;
  t_.assign(p, p + points);
  v_.assign(p + points, p + points * (1 + w));
  s_.assign(p + points * (1 + w), p + points * (1 + 2 * w));
  pos += 3 + points * (1 + 2 * w);
  return true;
}

}  // namespace blocksim
