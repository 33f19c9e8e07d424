// Helpers shared by the C++ tests.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "blocksim/jacobian.hpp"
#include "blocksim/sim_options.hpp"

// Expects `stmt` to throw E whose message contains every one of the given fragments.
#define EXPECT_THROW_MSG(stmt, E, ...)                                   \
  do {                                                                   \
    try {                                                                \
      stmt;                                                              \
      ADD_FAILURE() << "expected " #E " from: " #stmt;                   \
    } catch (const E& e_) {                                              \
      for (const std::string& frag_ : {__VA_ARGS__})                     \
        EXPECT_NE(std::string(e_.what()).find(frag_), std::string::npos) \
            << "message: " << e_.what() << "\n  lacks: " << frag_;       \
    }                                                                    \
  } while (0)

// Settings for accuracy tests: t in [0, t_end], output every output_step, tight tolerances.
inline blocksim::SimOptions tight_options(double t_end, double output_step, double rtol = 1e-10,
                                          double atol = 1e-12) {
  blocksim::SimOptions o;
  o.t_end = t_end;
  o.output_step = output_step;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// Every shipped diagram file (diagrams/**.json, not the subsystem files they use), sorted.
inline std::vector<std::string> shipped_diagrams() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(
           std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams"))
    if (e.path().extension() == ".json" && e.path().parent_path().filename() != "subsystems")
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Jacobian checks (blocksim/jacobian.hpp): |assembled - central| <= tol * (1 + the row's largest
// entry), and the central differences are (to the same tolerance) zero outside the pattern.
inline void expect_matches(const blocksim::JacobianAt& J, double tol, const std::string& where) {
  const int n = J.n;
  int reported = 0;
  for (int i = 0; i < n; ++i) {
    double scale = 1.0;
    for (int j = 0; j < n; ++j) scale = std::max(scale, std::fabs(J.central[i * n + j]));
    for (int j = 0; j < n && reported < 5; ++j) {
      const double a = J.assembled[i * n + j], c = J.central[i * n + j];
      const bool ok = std::fabs(a - c) <= tol * scale;
      const bool inside = J.structural[i * n + j] || std::fabs(c) <= tol * scale;
      if (!ok || !inside) ++reported;
      EXPECT_TRUE(ok) << where << ": d(dx" << i << ")/dx" << j << " assembled " << a << ", central "
                      << c << " (row scale " << scale << ")";
      EXPECT_TRUE(inside) << where << ": d(dx" << i << ")/dx" << j << " = " << c
                          << " is outside the composed pattern";
    }
  }
}

// `base` run to t, with output only at the start and at t.
inline blocksim::SimOptions run_until(const blocksim::SimOptions& base, double t) {
  blocksim::SimOptions o = base;
  o.t_end = t;
  o.output_step = 0;
  o.output_times = {o.t_start, t};
  return o;
}
