// Trim (blocksim/trim.hpp): damped Gauss-Newton on [f(x, u) - d; y(x, u) - target; g(x, u) - u]
// with the linearisation's Jacobian, each trial point a fresh start instant (so modes follow the
// states); the diagnosis of inconsistent free signals and the check of the start are in
// trim_check.cpp.
#include "blocksim/trim.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"
#include "run.hpp"
#include "suggest.hpp"
#include "trim_check.hpp"

namespace blocksim {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// The equations and their Jacobian at one trial point.
struct Evaluation {
  Vector r;      // residuals: derivatives - d, outputs - targets, drivers - free values
  Vector scale;  // per equation: 1 + the size of its terms
  Matrix J;      // d r / d [x; u]
  std::shared_ptr<sim::Run> run;  // the run standing at the point (for its snapshot)
};

// The names of the continuous states, as the linear model gives them: "block" or "block[i]".
std::vector<std::string> state_names(const Model& m) {
  std::vector<std::string> out;
  for (int b : m.state_blocks()) {
    const FlatBlock& fb = m.blocks()[b];
    const int nx = fb.block->num_states();
    for (int i = 0; i < nx; ++i)
      out.push_back(nx == 1 ? fb.path : fb.path + "[" + std::to_string(i) + "]");
  }
  return out;
}

class Trimmer {
 public:
  Trimmer(const Model& m, const TrimOptions& t, const SimOptions& o)
      : model_(m), trim_(t), options_(o), state_names_(state_names(m)) {
    for (const FlatBlock& fb : m.blocks())
      if (fb.block->linearization_delay() != 0.0 &&
          fb.block->linearization_delay() != kLinearizationSteps)
        throw DiagramError("trim: " + describe_block(fb.path, fb.type) +
                               " looks into the past, which an equilibrium does not have",
                           "trim a variant of the diagram without it (at an equilibrium a delay "
                           "passes its input through), then run the diagram from the point");
    for (const auto& [name, value] : t.targets) {
      if (!std::isfinite(value))
        throw ParamError("targets", "the target of \"" + name + "\" is not finite");
      target_names_.push_back(name);
      for (auto& p : sim::analysis_points(m, {name}, "trim: target")) {
        targets_.push_back(std::move(p));
        target_values_.push_back(value);  // a wide signal: every element the same value
      }
    }
    free_ = sim::analysis_points(m, t.free, "trim: free signal");
    read_derivatives();
    const std::size_t n = static_cast<std::size_t>(m.num_states()),
                      equations = n + targets_.size() + free_.size(), unknowns = n + free_.size();
    if (equations * unknowns > kMaxTrimEntries)
      throw DiagramError("trim: " + std::to_string(equations) + " equations in " +
                             std::to_string(unknowns) + " unknowns, beyond the dense limit of " +
                             std::to_string(kMaxTrimEntries) + " Jacobian entries",
                         "trim a smaller part of the diagram (a subsystem on its own)");
  }

  TrimResult solve();

 private:
  // The requested derivatives by state name; every other state's is 0.
  void read_derivatives();
  // A fresh run standing at the start instant with states x and the free signals held at u.
  // Polls Ctrl-C and the timeout first: a trim makes no solver calls that would.
  Evaluation evaluate(const Vector& z);
  using Rows = std::vector<Eigen::Index>;
  // Gauss-Newton on the equations `rows` from z (moved to the last point); returns "" when
  // they converged, else why not.
  std::string iterate(Vector& z, Evaluation& e, const Rows& rows, TrimResult& out);
  // Phase 2: from a point where `rows` (the derivatives and targets) hold, the drivers' equations
  // too; a free signal whose equation cannot be met with the others is left out (the one
  // furthest from holding first) until the rest converge. z and e: the point reached, or as given.
  void make_consistent(Vector& z, Evaluation& e, Rows rows, TrimResult& out);
  void name_equations(TrimResult& out) const;

  const Model& model_;
  const TrimOptions& trim_;
  const SimOptions& options_;
  std::vector<std::string> target_names_;
  std::vector<sim::AnalysisPoint> targets_, free_;
  std::vector<double> target_values_;
  sim::StopPoll stop_{options_};
  int iterations_ = 0;
  std::vector<std::string> state_names_;
  Vector d_;  // the requested derivatives
  // Per free signal dropped by make_consistent(): d(driver output)/dx where it gave up.
  std::vector<std::vector<double>> tried_dg_dx_;
};

void Trimmer::read_derivatives() {
  d_ = Vector::Zero(static_cast<Eigen::Index>(state_names_.size()));
  std::vector<char> given(state_names_.size(), 0);
  for (const auto& [name, value] : trim_.derivatives) {
    const auto it = std::find(state_names_.begin(), state_names_.end(), name);
    if (it == state_names_.end()) {
      const std::string shown = name.size() <= 200 ? name : name.substr(0, 197) + "...";
      throw DiagramError("trim: derivative of \"" + shown + "\": there is no such state",
                         "name a state as trim reports them (\"block\", or \"block[i]\" for "
                         "element i of a block with several)" +
                             suggestion_hint(name, state_names_));
    }
    const auto i = static_cast<std::size_t>(it - state_names_.begin());
    if (!std::isfinite(value))
      throw ParamError("derivatives", "the derivative of \"" + name + "\" is not finite");
    if (given[i]) throw ParamError("derivatives", "\"" + name + "\" is given twice");
    given[i] = 1;
    d_[static_cast<Eigen::Index>(i)] = value;
  }
}

Evaluation Trimmer::evaluate(const Vector& z) {
  try {
    stop_.check(options_.t_start);
  } catch (const Interrupted&) {
    throw Interrupted("trim interrupted after " + std::to_string(iterations_) + " iterations",
                      options_.t_start);
  }
  const Model& m = model_;
  const int n = m.num_states();
  SimOptions o = options_;
  for (int b : m.state_blocks()) {
    const FlatBlock& fb = m.blocks()[b];
    const double* x = z.data() + fb.slots.x_offset;
    o.x0.emplace_back(fb.path, std::vector<double>(x, x + fb.block->num_states()));
  }
  const auto run = std::make_shared<sim::Run>(m, o);
  std::vector<std::pair<int, double>> held;
  for (std::size_t j = 0; j < free_.size(); ++j) held.emplace_back(free_[j].offset, z[n + j]);
  run->hold(std::move(held));
  run->start_only();
  const auto nu = free_.size(), nt = targets_.size(), nz = static_cast<std::size_t>(n) + nu;
  std::vector<double> driver(nu);
  for (std::size_t j = 0; j < nu; ++j) driver[j] = run->driver_output(free_[j].offset);
  LinearizeOptions how;
  how.open = trim_.free;
  how.at_start = true;
  std::vector<std::string> outputs = target_names_;
  outputs.insert(outputs.end(), trim_.free.begin(), trim_.free.end());
  // An opened signal as an output gives its driver's tangent (C, D rows of the drivers).
  const LinearModel lm = run->linear_model_here(trim_.free, outputs, how);
  const auto rows = static_cast<std::size_t>(n) + nt + nu;
  Evaluation e{Vector(rows), Vector(rows), Matrix(rows, nz), run};
  for (int i = 0; i < n; ++i) {
    e.r[i] = lm.dx[i] - d_[i];
    for (int j = 0; j < n; ++j) e.J(i, j) = lm.A[i * n + j];
    for (std::size_t j = 0; j < nu; ++j) e.J(i, n + j) = lm.B[i * nu + j];
  }
  for (std::size_t i = 0; i < nt + nu; ++i) {
    const auto row = static_cast<Eigen::Index>(n + i);
    const bool target = i < nt;
    e.r[row] = target ? lm.y[i] - target_values_[i] : driver[i - nt] - z[n + (i - nt)];
    for (int j = 0; j < n; ++j) e.J(row, j) = lm.C[i * n + j];
    for (std::size_t j = 0; j < nu; ++j) e.J(row, n + j) = lm.D[i * nu + j];
    if (!target) e.J(row, n + (i - nt)) -= 1.0;
  }
  // The size of each equation's terms: a residual is small next to what cancels in it.
  for (Eigen::Index i = 0; i < e.r.size(); ++i) {
    double requested = 0.0;
    if (i < n)
      requested = std::fabs(d_[i]);
    else if (i < n + static_cast<Eigen::Index>(nt))
      requested = std::fabs(target_values_[i - n]);
    e.scale[i] = 1.0 + (e.J.row(i).cwiseAbs() * z.cwiseAbs()).sum() + requested;
  }
  return e;
}

void Trimmer::name_equations(TrimResult& out) const {
  for (std::size_t i = 0; i < state_names_.size(); ++i)
    out.equations.push_back("d(" + state_names_[i] +
                            ")/dt = " + format_number(d_[static_cast<Eigen::Index>(i)], 10));
  for (std::size_t i = 0; i < targets_.size(); ++i)
    out.equations.push_back(targets_[i].name + " = " + format_number(target_values_[i], 10));
  for (const sim::AnalysisPoint& p : free_)
    out.equations.push_back(p.name + " = its driver's output");
}

std::string Trimmer::iterate(Vector& z, Evaluation& e, const Rows& rows, TrimResult& out) {
  auto scaled = [&rows](const Evaluation& ev) {
    return Vector(ev.r(rows).cwiseQuotient(ev.scale(rows)));
  };
  double phi = scaled(e).squaredNorm();
  for (;;) {
    if (rows.empty() || scaled(e).cwiseAbs().maxCoeff() <= trim_.tolerance) return "";
    if (out.iterations >= trim_.max_iterations)
      return "no convergence in " + std::to_string(trim_.max_iterations) + " iterations";
    iterations_ = ++out.iterations;
    // Minimum-norm least-squares step on the scaled equations.
    const Matrix Js = e.scale(rows).cwiseInverse().asDiagonal() * e.J(rows, Eigen::all);
    const Vector step = Js.completeOrthogonalDecomposition().solve(-scaled(e));
    bool improved = false;
    for (double alpha = 1.0; alpha > 1e-10; alpha *= 0.5) {
      const Vector trial = z + alpha * step;
      Evaluation et = evaluate(trial);
      const double phi_t = scaled(et).squaredNorm();
      if (std::isfinite(phi_t) && phi_t < (1 - 1e-4 * alpha) * phi) {
        z = trial;
        e = std::move(et);
        phi = phi_t;
        improved = true;
        break;
      }
    }
    if (!improved) return "stuck at a least-squares minimum of the residual (no step reduces it)";
  }
}

void Trimmer::make_consistent(Vector& z, Evaluation& e, Rows rows, TrimResult& out) {
  const Eigen::Index first = static_cast<Eigen::Index>(rows.size());
  for (std::size_t j = 0; j < free_.size(); ++j)
    rows.push_back(first + static_cast<Eigen::Index>(j));
  while (static_cast<Eigen::Index>(rows.size()) > first) {
    Vector trial = z;
    Evaluation et = e;
    if (iterate(trial, et, rows, out).empty()) {
      z = trial;
      e = std::move(et);
      return;
    }
    // Drop the free signal whose equation is furthest from holding there, and try the rest;
    // how its driver's output moves with the states where trim gave up explains why.
    auto worst = rows.begin() + first;
    for (auto it = worst; it != rows.end(); ++it)
      if (std::fabs(et.r[*it]) / et.scale[*it] > std::fabs(et.r[*worst]) / et.scale[*worst])
        worst = it;
    std::vector<double>& dg_dx = tried_dg_dx_[static_cast<std::size_t>(*worst - first)];
    for (int k = 0; k < model_.num_states(); ++k) dg_dx.push_back(et.J(*worst, k));
    rows.erase(worst);
  }
}

TrimResult Trimmer::solve() {
  const int n = model_.num_states();
  const auto nu = free_.size();
  const auto fixed = static_cast<Eigen::Index>(n + targets_.size());  // phase 1's equations
  Rows phase1(static_cast<std::size_t>(fixed));
  for (Eigen::Index i = 0; i < fixed; ++i) phase1[static_cast<std::size_t>(i)] = i;
  if (trim_.max_iterations < 1 || trim_.max_iterations > 100000)
    throw ParamError("max_iterations",
                     "must be 1 to 100000, got " + std::to_string(trim_.max_iterations));
  if (!(trim_.tolerance > 0 && trim_.tolerance < 1))
    throw ParamError("tolerance", "must be in (0, 1), got " + format_number(trim_.tolerance));
  // The start: the states the run would start from, the free signals as their drivers give them.
  Vector z(n + static_cast<Eigen::Index>(nu));
  {
    sim::Run start(model_, options_);
    start.start_only();
    LinearizeOptions how;
    how.at_start = true;
    const LinearModel lm = start.linear_model_here(trim_.free, {}, how);
    for (int i = 0; i < n; ++i) z[i] = lm.x[i];
    for (std::size_t j = 0; j < nu; ++j) z[n + j] = lm.u[j];
  }
  TrimResult out;
  tried_dg_dx_.assign(nu, {});
  Evaluation e = evaluate(z);
  // Phase 1: the derivatives and targets with the free signals held; phase 2: their drivers
  // too, from there.
  const std::string why = iterate(z, e, phase1, out);
  if (why.empty() && nu > 0) make_consistent(z, e, phase1, out);
  out.message = why.empty() ? "converged" : why;
  name_equations(out);
  out.states = state_names_;
  out.x.assign(z.data(), z.data() + n);
  for (std::size_t j = 0; j < nu; ++j) {
    out.free.push_back(free_[j].name);
    out.u.push_back(z[n + j]);
  }
  out.residuals.assign(e.r.data(), e.r.data() + e.r.size());
  out.residual = e.r.size() ? e.r.cwiseQuotient(e.scale).cwiseAbs().maxCoeff() : 0.0;
  for (Eigen::Index i = 0; i < e.r.size(); ++i)
    if (std::fabs(e.r[i]) / e.scale[i] > trim_.tolerance)
      out.unmet.push_back(out.equations[i] + " (residual " + format_number(e.r[i]) + ")");
  std::vector<std::string> notes;
  for (std::size_t j = 0; j < nu; ++j) {
    const Eigen::Index row = fixed + static_cast<Eigen::Index>(j);
    if (std::fabs(e.r[row]) / e.scale[row] <= trim_.tolerance) continue;
    std::vector<double> dg_dx = tried_dg_dx_[j];  // d(driver output)/dx
    if (dg_dx.empty())
      for (int k = 0; k < n; ++k) dg_dx.push_back(e.J(row, k));
    out.inconsistent.push_back(sim::describe_inconsistent(model_, free_[j].offset, free_[j].name,
                                                          z[n + j], z[n + j] + e.r[row], dg_dx,
                                                          state_names_));
  }
  if (!out.inconsistent.empty())
    notes.push_back("free signals inconsistent with their drivers: " + out.inconsistent.front() +
                    (out.inconsistent.size() > 1
                         ? " (and " + std::to_string(out.inconsistent.size() - 1) + " more)"
                         : std::string()));
  out.operating_point = std::make_shared<Snapshot>(e.run->snapshot_here());
  const sim::StartCheck start =
      sim::check_start(model_, options_, out.operating_point, free_, out.u, d_, e.scale.head(n),
                       state_names_, trim_.tolerance);
  out.start_dx = start.dx;
  if (!start.problem.empty()) notes.push_back(start.problem);
  out.ok = out.unmet.empty() && start.problem.empty();
  if (!out.ok && why.empty()) out.message = "the derivatives and targets hold";
  for (const std::string& note : notes) out.message += "; " + note;
  return out;
}

}  // namespace

TrimResult trim(const Model& model, const TrimOptions& trim, const SimOptions& options) {
  sim::check_request(model, options);
  return Trimmer(model, trim, options).solve();
}

}  // namespace blocksim
