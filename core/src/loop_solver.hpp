// The iteration that solves one algebraic loop at one evaluation (internal to the simulator).
//
// The loop's steps are evaluated with its torn signals' values assumed (the values in the signal
// buffer); evaluating its last steps, the torn outputs themselves, recomputes them: G(v). The
// loop is solved when G(v) = v. A damped Newton iteration on r(v) = G(v) - v, with r's Jacobian
// from one difference quotient per torn element and a dense LU: loops are torn at a few
// elements, so the matrix is small. Warm-started from the buffer (the last solution), so along
// a run one or two iterations are the rule. Every buffer is allocated here, once per run: the
// right-hand side allocates nothing.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace blocksim::sim {

class LoopSolver {
 public:
  enum class Outcome { Converged, NotConverged, NotFinite };
  static constexpr int kMaxIterations = 50;
  static constexpr int kMaxHalvings = 20;
  // Converged: every step |dv| <= kStepTol (1 + |v|), or every residual below kResidualTol
  // (1 + |v|) (the step is then below roundoff).
  static constexpr double kStepTol = 1e-12;
  static constexpr double kResidualTol = 1e-14;

  // tears: the torn elements in the signal buffer.
  explicit LoopSolver(std::vector<double*> tears)
      : tears_(std::move(tears)),
        m_(static_cast<Eigen::Index>(tears_.size())),
        v_(m_),
        r_(m_),
        vt_(m_),
        rt_(m_),
        dv_(m_),
        jac_(m_, m_),
        lu_(m_) {}

  // Solves the loop; eval() evaluates its steps from the buffer. On return the buffer holds
  // the steps evaluated at the last iterate.
  template <class Eval>
  Outcome solve(Eval&& eval) {
    for (Eigen::Index i = 0; i < m_; ++i)  // a NaN a failed evaluation left is no guess
      v_[i] = std::isfinite(*tears_[i]) ? *tears_[i] : 0.0;
    residual_at(v_, r_, eval);
    if (!r_.allFinite()) return Outcome::NotFinite;
    for (iterations_ = 0; iterations_ < kMaxIterations; ++iterations_) {
      if (small(r_, v_, kResidualTol)) return Outcome::Converged;
      jacobian(eval);
      lu_.compute(jac_);
      dv_ = lu_.solve(r_);
      dv_ *= -1.0;
      if (!dv_.allFinite()) return Outcome::NotConverged;  // a singular Jacobian
      const Step step = damped_step(eval);
      if (step == Step::Converged) return Outcome::Converged;
      if (step == Step::Stalled)  // NaN when the trials were, otherwise not converging
        return rt_.allFinite() ? Outcome::NotConverged : Outcome::NotFinite;
    }
    return Outcome::NotConverged;
  }

  // After solve(): the largest residual element and the iterations taken.
  double residual() const { return r_.size() ? r_.cwiseAbs().maxCoeff() : 0.0; }
  int iterations() const { return iterations_; }

 private:
  template <class Eval>
  void residual_at(const Eigen::VectorXd& v, Eigen::VectorXd& r, Eval& eval) {
    for (Eigen::Index i = 0; i < m_; ++i) *tears_[i] = v[i];
    eval();
    for (Eigen::Index i = 0; i < m_; ++i) r[i] = *tears_[i] - v[i];
  }

  // |d_i| <= tol (1 + |v_i|) for every element.
  static bool small(const Eigen::VectorXd& d, const Eigen::VectorXd& v, double tol) {
    for (Eigen::Index i = 0; i < d.size(); ++i)
      if (!(std::fabs(d[i]) <= tol * (1.0 + std::fabs(v[i])))) return false;
    return true;
  }

  // dr/dv by forward differences at v_ (r_ = r(v_)).
  template <class Eval>
  void jacobian(Eval& eval) {
    const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
    for (Eigen::Index j = 0; j < m_; ++j) {
      vt_ = v_;
      const double h = srur * std::max(1.0, std::fabs(v_[j]));
      vt_[j] += h;
      residual_at(vt_, rt_, eval);
      jac_.col(j) = (rt_ - r_) / h;
    }
  }

  enum class Step { Accepted, Converged, Stalled };
  // v_ + lambda dv_ with lambda halved until the residual decreases. Converged when the full
  // step is below tolerance; Stalled when no trial decreased it (the last one's values are in
  // the buffer).
  template <class Eval>
  Step damped_step(Eval& eval) {
    const double before = r_.norm();
    double lambda = 1.0;
    for (int k = 0; k < kMaxHalvings; ++k, lambda *= 0.5) {
      vt_ = v_ + lambda * dv_;
      residual_at(vt_, rt_, eval);
      if (!rt_.allFinite()) continue;
      if (k == 0 && small(dv_, vt_, kStepTol)) {
        accept();
        return Step::Converged;
      }
      if (rt_.norm() < before) {
        accept();
        return Step::Accepted;
      }
    }
    return Step::Stalled;
  }
  void accept() {
    v_.swap(vt_);
    r_.swap(rt_);
  }

  std::vector<double*> tears_;
  Eigen::Index m_;
  Eigen::VectorXd v_, r_, vt_, rt_, dv_;
  Eigen::MatrixXd jac_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  int iterations_ = 0;
};

}  // namespace blocksim::sim
