// Linearisation at a run's current point (blocksim/linearize.hpp) and the Jacobian check
// (blocksim/jacobian.hpp): directional derivatives through the JacobianAssembler, transport
// delays closed with Pade approximations.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "discretize.hpp"
#include "linearize_sampled.hpp"
#include "run.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace sim {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

std::vector<AnalysisPoint> analysis_points(const Model& m, const std::vector<std::string>& names,
                                           const std::string& what) {
  std::vector<AnalysisPoint> out;
  std::unordered_map<int, std::size_t> seen;  // element offset -> its entry in out
  for (const auto& n : names) {
    const SignalInfo* s = m.find_signal(n);
    if (!s) {
      std::vector<std::string> known;
      for (std::size_t i = 0; i < m.signals().size() && i < 5000; ++i)
        known.push_back(m.signals()[i].name);
      const std::string shown = n.size() <= 200 ? n : n.substr(0, 197) + "...";
      throw DiagramError(what + " \"" + shown + "\" is no signal", suggestion_hint(n, known));
    }
    for (int k = 0; k < s->width; ++k) {
      const std::string name = s->width == 1 ? n : n + "[" + std::to_string(k) + "]";
      // Twice the same unknown or equation would make the problem singular, not larger.
      const auto [it, first] = seen.emplace(s->offset + k, out.size());
      if (!first) {
        const std::string& before = out[it->second].name;
        throw DiagramError(what + " \"" + excerpt(name, 200) + "\" is given twice" +
                               (before == name ? "" : " (as \"" + excerpt(before, 200) + "\")"),
                           "list each signal once");
      }
      out.push_back({s->offset + k, name});
    }
  }
  return out;
}

namespace {

// A transport delay inside the model: its output elements are opened as extra inputs w, its
// input elements measured as extra outputs v, and w = Pade(s) v closes them again.
struct DelayElement {
  std::string name;  // "delay", or "delay[k]" for element k of a wide one
  double delay;
  AnalysisPoint in, out;  // the input element it reads (v) and its output element (w)
};

std::vector<DelayElement> find_delays(const Model& m, int pade_order) {
  std::vector<DelayElement> out;
  for (std::size_t b = 0; b < m.blocks().size(); ++b) {
    const FlatBlock& fb = m.blocks()[b];
    const double T = fb.block->linearization_delay();
    if (T == 0.0) continue;
    const std::string who = describe_block(fb.path, fb.type);
    if (T == kLinearizationSteps)
      throw DiagramError("linearize: " + who +
                             " changes its output in steps: its slope is zero wherever it is "
                             "linearised, which would cut every path through it",
                         "put a Gain of 1 in its place for the analysis (Simulink's \"treat as "
                         "gain when linearizing\")");
    if (T < 0)
      throw DiagramError("linearize: " + who +
                             " keeps a history of its own, which has no finite-dimensional "
                             "linearisation",
                         "linearise a variant of the diagram without it (for a Memory: a "
                         "UnitDelay with a sample time, linearised with sample_time), or open "
                         "the loop around it");
    if (pade_order <= 0)
      throw DiagramError(
          "linearize: " + who + " delays its input by " + format_number(T) +
              " s, which has no finite-dimensional linearisation",
          "approximate it by a Pade approximation, pade=N (order N = 3 to 6 is usual), or "
          "open the loop before it");
    const int width = fb.block->outputs()[0].width;
    for (int k = 0; k < width; ++k) {
      const std::string idx = width == 1 ? "" : "[" + std::to_string(k) + "]";
      out.push_back({fb.path + idx,
                     T,
                     {fb.slots.input_offsets[0] + k, fb.path + ".u" + idx},
                     {fb.slots.output_offsets[0] + k, fb.path + ".y" + idx}});
    }
  }
  return out;
}

// (A, B, C, D) of exp(-delay s) ~ Pade of order n: the controllable canonical form of the
// approximation in scaled time sigma = delay s (coefficients of order 1 whatever the delay),
// then divided by the delay.
void pade_realisation(double delay, int n, Matrix& A, Matrix& B, Matrix& C, double& D) {
  const auto [num, den] = pade(1.0, n);  // in sigma; descending powers, den[0] = c_n
  A = Matrix::Zero(n, n);
  B = Matrix::Zero(n, 1);
  C = Matrix::Zero(1, n);
  D = num[0] / den[0];
  for (int i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) {  // coefficient of sigma^k is index n - k
    const double a = den[n - k] / den[0], b = num[n - k] / den[0];
    A(n - 1, k) = -a;
    C(0, k) = b - D * a;
  }
  B(n - 1, 0) = 1.0;
  A /= delay;
  B /= delay;
}

Matrix view(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  Matrix M(rows, cols);
  std::copy(v.begin(), v.end(), M.data());
  return M;
}

void store(const Matrix& M, std::vector<double>& v) { v.assign(M.data(), M.data() + M.size()); }

// The model with its delays' outputs as the last d inputs and their inputs as the last d
// outputs, closed through the Pade approximations: states [x; z].
void close_delays(LinearModel& lm, const std::vector<DelayElement>& delays, int order,
                  std::size_t n_in, std::size_t n_out) {
  const auto n = lm.states.size(), d = delays.size(), m = n_in, p = n_out;
  const Matrix A = view(lm.A, n, n), B = view(lm.B, n, m + d), C = view(lm.C, p + d, n),
               D = view(lm.D, p + d, m + d);
  const auto q = static_cast<Eigen::Index>(order) * static_cast<Eigen::Index>(d);
  Matrix Ap = Matrix::Zero(q, q), Bp = Matrix::Zero(q, d), Cp = Matrix::Zero(d, q),
         Dp = Matrix::Zero(d, d);
  for (std::size_t i = 0; i < d; ++i) {
    Matrix a, b, c;
    double dd;
    pade_realisation(delays[i].delay, order, a, b, c, dd);
    const Eigen::Index o = static_cast<Eigen::Index>(i) * order;
    Ap.block(o, o, order, order) = a;
    Bp.block(o, i, order, 1) = b;
    Cp.block(i, o, 1, order) = c;
    Dp(i, i) = dd;
  }
  const auto N = static_cast<Eigen::Index>(n), M_ = static_cast<Eigen::Index>(m),
             P = static_cast<Eigen::Index>(p), Dd = static_cast<Eigen::Index>(d);
  // v = Cv x + Dvu u + Dvw w and w = Cp z + Dp v: w = Wx x + Wz z + Wu u.
  const Matrix Cv = C.bottomRows(Dd), Dvu = D.bottomLeftCorner(Dd, M_),
               Dvw = D.bottomRightCorner(Dd, Dd);
  const Matrix I = Matrix::Identity(Dd, Dd);
  const Eigen::PartialPivLU<Matrix> lu(I - Dp * Dvw);
  if (std::fabs(lu.determinant()) < 1e-12)
    throw DiagramError("linearize: the delays' Pade approximations close an algebraic loop",
                       "a delay's output reaches its input through direct feedthrough only");
  const Matrix Wx = lu.solve(Dp * Cv), Wz = lu.solve(Cp), Wu = lu.solve(Dp * Dvu);
  const Matrix Vx = Cv + Dvw * Wx, Vz = Dvw * Wz, Vu = Dvu + Dvw * Wu;
  const Matrix Bw = B.rightCols(Dd), Bu = B.leftCols(M_);
  const Matrix Cy = C.topRows(P), Dyu = D.topLeftCorner(P, M_), Dyw = D.topRightCorner(P, Dd);
  Matrix A2(N + q, N + q), B2(N + q, M_), C2(P, N + q), D2(P, M_);
  A2 << A + Bw * Wx, Bw * Wz, Bp * Vx, Ap + Bp * Vz;
  B2 << Bu + Bw * Wu, Bp * Vu;
  C2 << Cy + Dyw * Wx, Dyw * Wz;
  D2 = Dyu + Dyw * Wu;
  store(A2, lm.A);
  store(B2, lm.B);
  store(C2, lm.C);
  store(D2, lm.D);
  for (const DelayElement& e : delays)
    for (int k = 0; k < order; ++k)
      lm.states.push_back(e.name + ".pade[" + std::to_string(k) + "]");
  lm.x.resize(N + q, 0.0);
  lm.dx.resize(N + q, 0.0);
  lm.inputs.resize(m);
  lm.outputs.resize(p);
  lm.u.resize(m);
  lm.y.resize(p);
}

}  // namespace

LinearModel Run::linear_model_here(const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& outputs,
                                   const LinearizeOptions& how) {
  const Model& m = ev_.model();
  find_delays(m, how.pade_order);  // refusals first: they say more than a misspelt signal
  const std::vector<AnalysisPoint> in = analysis_points(m, inputs, "linearize: input"),
                                   out = analysis_points(m, outputs, "linearize: output");
  std::vector<int> opened;
  for (const AnalysisPoint& p : analysis_points(m, how.open, "linearize: opening"))
    opened.push_back(p.offset);
  if (how.sample_time > 0 || !sampled_blocks(m).empty())
    return sampled_model_here(in, out, opened, how);
  return continuous_model_here(in, out, opened, how.pade_order);
}

LinearModel Run::continuous_model_here(std::vector<AnalysisPoint> in,
                                       std::vector<AnalysisPoint> out,
                                       const std::vector<int>& opened, int pade_order) {
  const Model& m = ev_.model();
  const std::vector<DelayElement> delays = find_delays(m, pade_order);
  const std::size_t n_in = in.size(), n_out = out.size();
  for (const DelayElement& e : delays) {  // the delays as extra inputs and outputs
    in.push_back(e.out);
    out.push_back(e.in);
  }
  const int n = m.num_states();
  const auto nn = static_cast<std::size_t>(n), ni = in.size(), no = out.size();
  LinearModel lm;
  lm.t = ev_.frame.t;
  lm.x.assign(ev_.x.begin(), ev_.x.begin() + n);
  for (int b : m.state_blocks()) {
    const FlatBlock& fb = m.blocks()[b];
    const int nx = fb.block->num_states();
    for (int i = 0; i < nx; ++i)
      lm.states.push_back(nx == 1 ? fb.path : fb.path + "[" + std::to_string(i) + "]");
  }
  for (const AnalysisPoint& p : in) lm.inputs.push_back(p.name);
  for (const AnalysisPoint& p : out) lm.outputs.push_back(p.name);
  lm.A.assign(nn * nn, 0.0);
  lm.B.assign(nn * ni, 0.0);
  lm.C.assign(no * nn, 0.0);
  lm.D.assign(no * ni, 0.0);
  JacobianAssembler jac(ev_, opt_.rtol, opt_.atol, true);
  jac.open(opened);
  jac.use_central_differences();
  std::vector<double> xs(lm.x), seed(std::max<std::size_t>(nn, 1), 0.0);
  if (n == 0) xs.assign(1, 0.0);
  auto fail = [&] {
    if (!ev_.nonfinite.empty()) ev_.nonfinite.raise();
    throw SolverError("linearize: a value is not finite at t = " + fmt_time(lm.t), "", lm.t);
  };
  if (!jac.prepare(lm.t, xs.data())) fail();
  lm.dx.assign(std::max<std::size_t>(nn, 1), 0.0);
  if (n > 0 && ev_.eval_derivatives(lm.dx.data()) != 0) fail();
  lm.dx.resize(nn);
  for (const AnalysisPoint& p : in) lm.u.push_back(ev_.signals[p.offset]);
  for (const AnalysisPoint& p : out) lm.y.push_back(ev_.signals[p.offset]);
  // Increments of the size that balances truncation and rounding in a central difference,
  // cbrt(eps) times the value's scale (they cancel for blocks with partials).
  const double step = std::cbrt(std::numeric_limits<double>::epsilon());
  const double typical = opt_.atol > 0 ? opt_.atol / opt_.rtol : 1.0;
  auto column = [&](int inject, double inc, std::vector<double>& top, std::vector<double>& bottom,
                    std::size_t col, std::size_t cols) {
    if (!jac.direction(seed.data(), inject, inject >= 0 ? inc : 0.0)) fail();
    for (std::size_t i = 0; i < nn; ++i) top[i * cols + col] = jac.derivative_tangent()[i] / inc;
    for (std::size_t i = 0; i < no; ++i)
      bottom[i * cols + col] = jac.signal_tangent(out[i].offset) / inc;
  };
  for (std::size_t j = 0; j < nn; ++j) {
    const double inc = step * std::max({std::fabs(lm.x[j]), typical, 1e-300});
    seed[j] = inc;
    column(-1, inc, lm.A, lm.C, j, nn);
    seed[j] = 0.0;
  }
  for (std::size_t j = 0; j < ni; ++j) {
    const double inc = step * std::max(1.0, std::fabs(ev_.signals[in[j].offset]));
    column(in[j].offset, inc, lm.B, lm.D, j, ni);
  }
  if (!delays.empty()) close_delays(lm, delays, pade_order, n_in, n_out);
  return lm;
}

JacobianAt Run::jacobian_here() {
  const Model& m = ev_.model();
  JacobianAt out;
  out.n = m.num_states();
  out.t = ev_.frame.t;
  out.x.assign(ev_.x.begin(), ev_.x.begin() + out.n);
  if (out.n == 0) return out;
  if (!jac_) jac_ = std::make_unique<JacobianAssembler>(ev_, opt_.rtol, opt_.atol);
  const auto n = static_cast<std::size_t>(out.n);
  const CscPattern& p = jac_->pattern();
  std::vector<double> values(p.row.size());
  std::vector<double> xs(out.x), f0(n), fp(n), fm(n);
  ev_.set_frame(out.t, xs.data());
  ev_.eval_rhs_outputs();
  ev_.eval_derivatives(f0.data());
  jac_->evaluate(out.t, xs.data(), f0.data(), values.data());
  out.assembled.assign(n * n, 0.0);
  out.structural.assign(n * n, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) {
      out.assembled[p.row[k] * n + j] = values[k];
      out.structural[p.row[k] * n + j] = 1;
    }
  out.central.assign(n * n, 0.0);
  const double typical = opt_.atol > 0 ? opt_.atol / opt_.rtol : 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = std::cbrt(2.2e-16) * std::max({std::fabs(out.x[j]), typical, 1e-300});
    auto rhs_at = [&](double xj, std::vector<double>& f) {
      xs[j] = xj;
      ev_.set_frame(out.t, xs.data());
      ev_.eval_rhs_outputs();
      ev_.eval_derivatives(f.data());
    };
    rhs_at(out.x[j] + h, fp);
    rhs_at(out.x[j] - h, fm);
    xs[j] = out.x[j];
    for (std::size_t i = 0; i < n; ++i) out.central[i * n + j] = (fp[i] - fm[i]) / (2 * h);
  }
  out.colours = jac_->colours();
  out.numeric_blocks = jac_->numeric_blocks();
  return out;
}

}  // namespace sim

std::pair<std::vector<double>, std::vector<double>> pade(double delay, int n) {
  if (!(delay >= 0) || !std::isfinite(delay))
    throw ParamError("delay", "must be finite and >= 0, got " + format_number(delay));
  if (n < 1 || n > 20)
    throw ParamError("pade", "the order must be 1 to 20, got " + std::to_string(n));
  // exp(-sT) ~ sum_k (-1)^k c_k (sT)^k / sum_k c_k (sT)^k, c_k = (2n-k)! n! / ((2n)! k! (n-k)!):
  // c_k = c_{k-1} (n - k + 1) / (k (2n - k + 1)).
  std::vector<double> num(n + 1), den(n + 1);
  double c = 1.0, Tk = 1.0;
  for (int k = 0; k <= n; ++k) {
    if (k > 0) {
      c *= double(n - k + 1) / (double(k) * double(2 * n - k + 1));
      Tk *= delay;
    }
    den[n - k] = c * Tk;
    num[n - k] = (k % 2 ? -1.0 : 1.0) * c * Tk;
  }
  return {num, den};
}

namespace {

// The linear model is dense (A alone is n^2 doubles): refused beyond kMaxLinearEntries before
// any work, so that a diagram of 10^5 states cannot ask for 80 GB.
void check_dense_size(const Model& m, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const LinearizeOptions& how) {
  const std::size_t delays = sim::find_delays(m, how.pade_order).size();
  const sim::SampledSize sampled = sim::sampled_size(m);  // the discrete parts' extras
  const std::size_t n = static_cast<std::size_t>(m.num_states()) +
                        delays * static_cast<std::size_t>(how.pade_order) + sampled.states,
                    ni = sim::analysis_points(m, inputs, "linearize: input").size() + delays +
                         sampled.inputs,
                    no = sim::analysis_points(m, outputs, "linearize: output").size() + delays +
                         sampled.outputs;
  if ((n + no) * (n + ni) <= kMaxLinearEntries) return;
  throw DiagramError(
      "linearize: the linear model would have " + std::to_string(n) + " states, " +
          std::to_string(ni) + " inputs and " + std::to_string(no) + " outputs, " +
          std::to_string((n + no) * (n + ni)) + " dense matrix entries, beyond the limit of " +
          std::to_string(kMaxLinearEntries) + " (" +
          std::to_string(kMaxLinearEntries * sizeof(double) >> 20) + " MB)",
      "linearize a smaller part of the diagram (a subsystem on its own) or fewer signals");
}

}  // namespace

LinearModel linearize(const Model& model, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const SimOptions& options,
                      const LinearizeOptions& how) {
  sim::check_request(model, options);
  if (how.pade_order < 0 || how.pade_order > 20)
    throw ParamError("pade", "the order must be 0 (delays refused) to 20, got " +
                                 std::to_string(how.pade_order));
  if (!(how.sample_time >= 0) || !std::isfinite(how.sample_time))
    throw ParamError("sample_time", "must be 0 (a continuous model) or a period > 0, got " +
                                        format_number(how.sample_time));
  sim::parse_conversion(how.method);  // checks it before the run
  check_dense_size(model, inputs, outputs, how);
  sim::Run run(model, options);
  if (how.at_start)
    run.start_only();
  else
    run.run();
  return run.linear_model_here(inputs, outputs, how);
}

JacobianAt jacobian_at(const Model& model, const SimOptions& options) {
  sim::check_request(model, options);
  sim::Run run(model, options);
  run.run();
  return run.jacobian_here();
}

}  // namespace blocksim
