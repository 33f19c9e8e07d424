// Trim (blocksim/trim.hpp): damped Gauss-Newton on [f(x, u); y(x, u) - target] with the
// linearisation's Jacobian, each trial point a fresh start instant (so modes follow the states).
#include "blocksim/trim.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"
#include "run.hpp"

namespace blocksim {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

// The equations and their Jacobian at one trial point.
struct Evaluation {
  Vector r;       // residuals: derivatives, then outputs - targets
  Vector scale;   // per equation: 1 + the size of its terms
  Matrix J;       // d r / d [x; u]
  sim::Run* run;  // the run standing at the point (for its snapshot)
};

class Trimmer {
 public:
  Trimmer(const Model& m, const TrimOptions& t, const SimOptions& o)
      : model_(m), trim_(t), options_(o) {
    for (const FlatBlock& fb : m.blocks())
      if (fb.block->linearization_delay() != 0.0)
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
    const std::size_t n = static_cast<std::size_t>(m.num_states()), equations = n + targets_.size(),
                      unknowns = n + free_.size();
    if (equations * unknowns > kMaxTrimEntries)
      throw DiagramError("trim: " + std::to_string(equations) + " equations in " +
                             std::to_string(unknowns) + " unknowns, beyond the dense limit of " +
                             std::to_string(kMaxTrimEntries) + " Jacobian entries",
                         "trim a smaller part of the diagram (a subsystem on its own)");
  }

  TrimResult solve();

 private:
  // A fresh run standing at the start instant with states x and the free signals held at u.
  // Polls Ctrl-C and the timeout first: a trim makes no solver calls that would.
  Evaluation evaluate(const Vector& z);
  void name_equations(TrimResult& out) const;

  const Model& model_;
  const TrimOptions& trim_;
  const SimOptions& options_;
  std::vector<std::string> target_names_;
  std::vector<sim::AnalysisPoint> targets_, free_;
  std::vector<double> target_values_;
  std::unique_ptr<sim::Run> run_;
  sim::StopPoll stop_{options_};
  int iterations_ = 0;
  std::vector<std::string> state_names_;
  Vector z0_;
};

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
  run_ = std::make_unique<sim::Run>(m, o);
  std::vector<std::pair<int, double>> held;
  for (std::size_t j = 0; j < free_.size(); ++j) held.emplace_back(free_[j].offset, z[n + j]);
  run_->hold(std::move(held));
  run_->start_only();
  LinearizeOptions how;
  how.open = trim_.free;
  how.at_start = true;
  const LinearModel lm = run_->linear_model_here(trim_.free, target_names_, how);
  if (state_names_.empty()) state_names_ = lm.states;
  const auto nu = free_.size(), nt = targets_.size(), nz = static_cast<std::size_t>(n) + nu;
  Evaluation e{Vector(n + nt), Vector(n + nt), Matrix(n + nt, nz), run_.get()};
  for (int i = 0; i < n; ++i) {
    e.r[i] = lm.dx[i];
    for (int j = 0; j < n; ++j) e.J(i, j) = lm.A[i * n + j];
    for (std::size_t j = 0; j < nu; ++j) e.J(i, n + j) = lm.B[i * nu + j];
  }
  for (std::size_t i = 0; i < nt; ++i) {
    e.r[n + i] = lm.y[i] - target_values_[i];
    for (int j = 0; j < n; ++j) e.J(n + i, j) = lm.C[i * n + j];
    for (std::size_t j = 0; j < nu; ++j) e.J(n + i, n + j) = lm.D[i * nu + j];
  }
  // The size of each equation's terms: a residual is small next to what cancels in it.
  for (Eigen::Index i = 0; i < e.r.size(); ++i)
    e.scale[i] = 1.0 + (e.J.row(i).cwiseAbs() * z.cwiseAbs()).sum() +
                 (i >= n ? std::fabs(target_values_[i - n]) : 0.0);
  return e;
}

void Trimmer::name_equations(TrimResult& out) const {
  for (const auto& s : state_names_) out.equations.push_back("d(" + s + ")/dt = 0");
  for (std::size_t i = 0; i < targets_.size(); ++i)
    out.equations.push_back(targets_[i].name + " = " + format_number(target_values_[i], 10));
}

TrimResult Trimmer::solve() {
  const int n = model_.num_states();
  const auto nu = free_.size();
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
  auto merit = [](const Evaluation& e) { return e.r.cwiseQuotient(e.scale).squaredNorm(); };
  Evaluation e = evaluate(z);
  double phi = merit(e);
  out.message = "converged";
  for (;;) {
    out.residual = e.r.cwiseQuotient(e.scale).cwiseAbs().maxCoeff();
    if (e.r.size() == 0 || out.residual <= trim_.tolerance) break;
    if (out.iterations >= trim_.max_iterations) {
      out.message = "no convergence in " + std::to_string(trim_.max_iterations) + " iterations";
      break;
    }
    iterations_ = ++out.iterations;
    // Minimum-norm least-squares step on the scaled equations.
    const Matrix Js = e.scale.cwiseInverse().asDiagonal() * e.J;
    const Vector step = Js.completeOrthogonalDecomposition().solve(-e.r.cwiseQuotient(e.scale));
    bool improved = false;
    for (double alpha = 1.0; alpha > 1e-10; alpha *= 0.5) {
      const Vector trial = z + alpha * step;
      Evaluation et = evaluate(trial);
      const double phi_t = merit(et);
      if (std::isfinite(phi_t) && phi_t < (1 - 1e-4 * alpha) * phi) {
        z = trial;
        e = std::move(et);
        phi = phi_t;
        improved = true;
        break;
      }
    }
    if (!improved) {
      out.message = "stuck at a least-squares minimum of the residual (no step reduces it)";
      e = evaluate(z);
      break;
    }
  }
  name_equations(out);
  out.states = state_names_;
  out.x.assign(z.data(), z.data() + n);
  for (std::size_t j = 0; j < nu; ++j) {
    out.free.push_back(free_[j].name);
    out.u.push_back(z[n + j]);
  }
  out.residuals.assign(e.r.data(), e.r.data() + e.r.size());
  for (Eigen::Index i = 0; i < e.r.size(); ++i)
    if (std::fabs(e.r[i]) / e.scale[i] > trim_.tolerance)
      out.unmet.push_back(out.equations[i] + " (residual " + format_number(e.r[i]) + ")");
  out.ok = out.unmet.empty();
  if (!out.ok && out.message == "converged") out.message = "not converged";
  out.operating_point = std::make_shared<Snapshot>(e.run->snapshot_here());
  return out;
}

}  // namespace

TrimResult trim(const Model& model, const TrimOptions& trim, const SimOptions& options) {
  sim::check_request(model, options);
  return Trimmer(model, trim, options).solve();
}

}  // namespace blocksim
