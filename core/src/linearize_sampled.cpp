// Sampled-data and multirate linearisation (blocksim/linearize.hpp): the continuous part with
// the sampled blocks' outputs cut, each sampled block's update differentiated through its own
// on_sample_hit, conversions between time bases (discretize.hpp), then everything connected.
//
// With w the analysis inputs, yd the sampled blocks' output elements (held between hits) and ud
// the elements their inputs read, the continuous part (linearize.cpp, with yd opened) is
//     x' = A x + Bw w + By yd,   y = Cy x + Dyw w + Dyy yd,   ud = Cu x + Duw w + Duy yd,
// discretised at Ts when sample_time > 0. The sampled blocks, each converted to the model's
// time base, are z+ = Az z + Bz ud (z+: z[k+1] or dz/dt), yd = Cz z + Dz ud. Eliminating yd,
//     (I - Dz Duy) yd = Dz Cu x + Cz z + Dz Duw w   =: Yx x + Yz z + Yw w   (times the inverse)
//     ud = Cu x + Duw w + Duy yd                     =: Ux x + Uz z + Uw w
//     [x; z]+ = [A + By Yx, By Yz; Bz Ux, Az + Bz Uz] [x; z] + [Bw + By Yw; Bz Uw] w
//     y = [Cy + Dyy Yx, Dyy Yz] [x; z] + (Dyw + Dyy Yw) w.
// A singular I - Dz Duy is a loop through sample hits without delay (the run refuses it too).
#include "linearize_sampled.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "blocksim/errors.hpp"
#include "discretize.hpp"
#include "run.hpp"

namespace blocksim::sim {

std::vector<int> sampled_blocks(const Model& m) {
  std::vector<int> out;
  for (std::size_t b = 0; b < m.blocks().size(); ++b)
    if (!m.blocks()[b].block->sample_times().empty()) out.push_back(static_cast<int>(b));
  return out;
}

SampledSize sampled_size(const Model& m) {
  SampledSize s;
  for (int b : sampled_blocks(m)) {
    const Block& blk = *m.blocks()[b].block;
    s.states += static_cast<std::size_t>(blk.num_discrete_states());
    for (const OutputPort& p : blk.outputs()) {
      s.inputs += static_cast<std::size_t>(p.width);
      s.outputs += static_cast<std::size_t>(p.width);
    }
    for (const InputPort& p : blk.inputs()) s.outputs += static_cast<std::size_t>(p.width);
  }
  return s;
}

namespace {

using Matrix = Eigen::MatrixXd;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One block with a sample time: where its signals sit, and its local model about the point.
struct Sampled {
  int block = 0;
  std::string who;  // "block \"pid\" (type Pid)"
  double period = 0, offset = 0;
  std::vector<int> inputs;   // the distinct connected signal elements it reads (its ud)
  std::vector<int> outputs;  // its output elements, port after port (its yd)
  // z[k+1] = A z + B u, y = C z + D u (y just after the hit) at its period, then converted to
  // the model's time base; with its states' names, values and the change of the next hit.
  StateSpaceMatrices local;
  std::vector<std::string> states;
  std::vector<double> z, dz;
};

Matrix from_rows(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  return Eigen::Map<const RowMajor>(v.data(), static_cast<Eigen::Index>(rows),
                                    static_cast<Eigen::Index>(cols));
}

// The largest |entry|, 0 for an empty matrix (a model without continuous states).
template <class M>
double largest(const M& m) {
  return m.size() > 0 ? m.cwiseAbs().maxCoeff() : 0.0;
}

void to_rows(const Matrix& M, std::vector<double>& v) {
  const RowMajor R = M;
  v.assign(R.data(), R.data() + R.size());
}

Sampled describe_sampled(const Model& m, int b) {
  const FlatBlock& fb = m.blocks()[b];
  const Block& blk = *fb.block;
  Sampled s;
  s.block = b;
  s.who = describe_block(fb.path, fb.type);
  if (blk.sample_times().size() != 1)
    throw DiagramError("linearize: " + s.who + " has " + std::to_string(blk.sample_times().size()) +
                           " sample times; linearisation takes blocks of one rate",
                       "split it into blocks of one sample time each");
  s.period = blk.sample_times()[0].period;
  s.offset = blk.sample_times()[0].offset;
  for (std::size_t p = 0; p < blk.inputs().size(); ++p) {
    if (!fb.slots.input_connected[p]) continue;
    for (int k = 0; k < fb.slots.input_widths[p]; ++k) {
      const int o = fb.slots.input_offsets[p] + k;
      if (std::find(s.inputs.begin(), s.inputs.end(), o) == s.inputs.end()) s.inputs.push_back(o);
    }
  }
  for (std::size_t p = 0; p < blk.outputs().size(); ++p)
    for (int k = 0; k < blk.outputs()[p].width; ++k)
      s.outputs.push_back(fb.slots.output_offsets[p] + k);
  return s;
}

// Blocks sampled at Ts must hit at the same instants: the model is one of those instants.
void check_offsets(const std::vector<Sampled>& blocks, double Ts) {
  const Sampled* first = nullptr;
  for (const Sampled& s : blocks) {
    if (std::fabs(s.period - Ts) > 1e-9 * Ts) continue;
    if (!first) {
      first = &s;
      continue;
    }
    const double shift = std::remainder(s.offset - first->offset, Ts);
    if (std::fabs(shift) > 1e-9 * Ts)
      throw DiagramError("linearize: " + s.who + " hits at offset " + format_number(s.offset) +
                             " s, " + first->who + " at " + format_number(first->offset) +
                             " s: a model at sample time " + format_number(Ts) +
                             " s has one sampling instant per period",
                         "give the blocks sampled at that period the same offset");
  }
}

// Restores what the difference quotients of one block move, whatever happens.
struct Restore {
  double* xd;
  std::vector<double> z0;
  double* signals;
  const std::vector<int>& offsets;
  std::vector<double> u0;
  ~Restore() {
    std::copy(z0.begin(), z0.end(), xd);
    for (std::size_t i = 0; i < offsets.size(); ++i) signals[offsets[i]] = u0[i];
  }
};

// (f(v + h) - f(v - h)) / 2h with h = cbrt(eps) s and with h = 1e-3 s (s = max(1, |v|)): the
// larger step where both agree to the smaller one's rounding (an affine map, as the built-in
// blocks' updates are: relative errors of 1e-13 instead of 1e-11, which matter next to a double
// pole at z = 1), else the smaller (a kink, such as a limit, close by).
template <class F>
Eigen::VectorXd central_slope(double v, F&& f) {
  const double eps = std::numeric_limits<double>::epsilon(), s = std::max(1.0, std::fabs(v));
  const double small = std::cbrt(eps) * s, large = 1e-3 * s;
  const Eigen::VectorXd plus = f(v + small), minus = f(v - small);
  const Eigen::VectorXd fine = (plus - minus) / (2 * small);
  if (fine.size() == 0) return fine;
  const Eigen::VectorXd coarse = (f(v + large) - f(v - large)) / (2 * large);
  const double rounding =
      8 * eps * std::max({1.0, plus.lpNorm<Eigen::Infinity>(), minus.lpNorm<Eigen::Infinity>()}) /
      (2 * small);
  return (coarse - fine).lpNorm<Eigen::Infinity>() <= rounding ? coarse : fine;
}

// The block's update z+ = F(z, u) (one on_sample_hit) and outputs y = G(z) about the point, by
// central differences (central_slope: exact to rounding for the built-in blocks' linear updates):
//     A = dF/dz, B = dF/du, C = dG/dz A, D = dG/dz B   (y just after the hit).
// The frame stands at the point, outputs evaluated.
void local_model(ModelEval& ev, Sampled& s) {
  const FlatBlock& fb = ev.block(s.block);
  const Block& blk = *fb.block;
  const int nz = blk.num_discrete_states();
  const auto nu = static_cast<Eigen::Index>(s.inputs.size()),
             ny = static_cast<Eigen::Index>(s.outputs.size());
  double* xd = ev.xd.data() + fb.slots.xd_offset;
  double* sig = ev.signals.data();
  Restore keep{xd, std::vector<double>(xd, xd + nz), sig, s.inputs, {}};
  for (int o : s.inputs) keep.u0.push_back(sig[o]);
  const double* x = ev.frame.x + fb.slots.x_offset;
  const std::vector<double> x0(x, x + blk.num_states());
  const std::vector<double>& z0 = keep.z0;

  Eigen::VectorXd after(nz), y(ny);
  auto update = [&]() -> const Eigen::VectorXd& {  // one hit from xd and the signals as they are
    EventContext ec = ev.event_context(s.block);
    ev.guarded(s.block, [&] { blk.on_sample_hit(0, ec); });
    ev.changed = false;
    std::copy(xd, xd + nz, after.data());
    std::copy(z0.begin(), z0.end(), xd);
    if (!std::equal(x0.begin(), x0.end(), x))
      throw DiagramError("linearize: " + s.who +
                             " changes continuous states at its sample hits, which the "
                             "linearisation does not represent",
                         "keep its continuous states in a block of their own");
    return after;
  };
  auto output = [&]() -> const Eigen::VectorXd& {  // its outputs from xd, port after port
    double* out = y.data();
    for (std::size_t p = 0; p < blk.outputs().size(); ++p) {
      ev.guarded(s.block, [&] { blk.calc_output(ev.context(s.block), static_cast<int>(p), out); });
      out += blk.outputs()[p].width;
    }
    return y;
  };
  Matrix Fz(nz, nz), Fu(nz, nu), Gz(ny, nz);
  for (int j = 0; j < nz; ++j) {  // [G; F] along discrete state j
    const Eigen::VectorXd d = central_slope(z0[j], [&](double v) {
      xd[j] = v;
      const Eigen::VectorXd g = output(), f = update();  // update() leaves xd at z0
      Eigen::VectorXd gf(ny + nz);
      gf << g, f;
      return gf;
    });
    Gz.col(j) = d.head(ny);
    Fz.col(j) = d.tail(nz);
  }
  for (Eigen::Index i = 0; i < nu; ++i) {  // F along input element i
    double* u = sig + s.inputs[i];
    Fu.col(i) = central_slope(keep.u0[i], [&](double v) {
      *u = v;
      Eigen::VectorXd f = update();
      *u = keep.u0[i];
      return f;
    });
  }
  const Eigen::VectorXd change = update() - Eigen::Map<const Eigen::VectorXd>(z0.data(), nz);
  if (!Fz.allFinite() || !Fu.allFinite() || !Gz.allFinite() || !change.allFinite())
    throw DiagramError("linearize: " + s.who +
                           ": a difference quotient of its update or "
                           "output is not finite at the point",
                       "linearise at another point (at=)");
  const Matrix C = Gz * Fz, D = Gz * Fu;
  // States nothing reads (a hold's copy of its input, the input a transfer function keeps)
  // are dropped, until none is left: z_j is read when another state's update or an output
  // depends on it.
  std::vector<char> alive(nz, 1);
  for (bool again = true; again;) {
    again = false;
    for (int j = 0; j < nz; ++j) {
      if (!alive[j]) continue;
      bool read = C.col(j).any();
      for (int i = 0; i < nz && !read; ++i) read = i != j && alive[i] && Fz(i, j) != 0.0;
      if (!read) {
        alive[j] = 0;
        again = true;
      }
    }
  }
  std::vector<int> kept;
  for (int j = 0; j < nz; ++j)
    if (alive[j]) kept.push_back(j);
  const auto nk = static_cast<Eigen::Index>(kept.size());
  Matrix A(nk, nk), B(nk, nu), Ck(ny, nk);
  Eigen::VectorXd zk(nk), dzk(nk);
  for (Eigen::Index a = 0; a < nk; ++a) {
    for (Eigen::Index b = 0; b < nk; ++b) A(a, b) = Fz(kept[a], kept[b]);
    if (B.cols() > 0) B.row(a) = Fu.row(kept[a]);  // (a row of no columns: see below)
    Ck.col(a) = C.col(kept[a]);
    zk[a] = z0[kept[a]];
    dzk[a] = change[kept[a]];
  }
  // What is left may still hold a part its output never shows (the previous input of a
  // DiscreteIntegrator, folded into its output at the next hit): then the model keeps the
  // observable part, in an orthonormal basis T of the observability matrix's row space
  // (its kernel is invariant under A): A' = T A T', B' = T B, C' = C T'.
  Matrix O(ny * nk, nk), T = Matrix::Identity(nk, nk);
  Matrix CAk = Ck;
  for (Eigen::Index k = 0; k < nk; ++k) {
    O.middleRows(k * ny, ny) = CAk;
    CAk = CAk * A;
  }
  Eigen::Index rank = 0;
  if (O.size() > 0) {
    const Eigen::JacobiSVD<Matrix> svd(O, Eigen::ComputeFullV);
    for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k)
      if (svd.singularValues()[k] > 1e-10 * svd.singularValues()[0]) ++rank;
    T = svd.matrixV().leftCols(rank).transpose();
  }
  const std::string path = fb.path;
  if (rank == nk) {
    s.local = {A, B, Ck, D};
    for (int j : kept) s.states.push_back(path + ".xd[" + std::to_string(j) + "]");
  } else {
    s.local = {T * A * T.transpose(), T * B, Ck * T.transpose(), D};
    zk = T * zk;
    dzk = T * dzk;
    for (Eigen::Index k = 0; k < rank; ++k)
      s.states.push_back(path + ".z[" + std::to_string(k) + "]");
  }
  s.z.assign(zk.data(), zk.data() + zk.size());
  s.dz.assign(dzk.data(), dzk.data() + dzk.size());
}

Matrix block_diagonal(const std::vector<Sampled>& blocks, Matrix StateSpaceMatrices::*part) {
  Eigen::Index rows = 0, cols = 0;
  for (const Sampled& s : blocks) rows += (s.local.*part).rows(), cols += (s.local.*part).cols();
  Matrix M = Matrix::Zero(rows, cols);
  Eigen::Index r = 0, c = 0;
  for (const Sampled& s : blocks) {
    const Matrix& P = s.local.*part;
    M.block(r, c, P.rows(), P.cols()) = P;
    r += P.rows();
    c += P.cols();
  }
  return M;
}

// m.block(...) as a copy. Eigen forms a block of a matrix without elements by offsetting its null
// data pointer (undefined behaviour, which UBSan reports): empty pieces are made, not cut.
Matrix piece(const Matrix& m, Eigen::Index row, Eigen::Index col, Eigen::Index rows,
             Eigen::Index cols) {
  if (rows == 0 || cols == 0) return Matrix(rows, cols);
  return m.block(row, col, rows, cols);
}

}  // namespace

LinearModel Run::sampled_model_here(const std::vector<AnalysisPoint>& in,
                                    const std::vector<AnalysisPoint>& out,
                                    const std::vector<int>& opened, const LinearizeOptions& how) {
  const Model& m = ev_.model();
  const Conversion conversion = parse_conversion(how.method);
  const double Ts = how.sample_time;
  std::vector<Sampled> blocks;
  for (int b : sampled_blocks(m)) blocks.push_back(describe_sampled(m, b));
  if (Ts > 0) check_offsets(blocks, Ts);

  // Which sampled output element each signal element is (-1: none), and the user's openings.
  const auto signals = static_cast<std::size_t>(m.signal_size());
  std::vector<int> yd_index(signals, -1), yd_owner;
  std::vector<char> user_opened(signals, 0);
  for (int o : opened) user_opened[o] = 1;
  std::vector<int> yd_offsets;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (int o : blocks[b].outputs) {
      yd_index[o] = static_cast<int>(yd_offsets.size());
      yd_offsets.push_back(o);
      yd_owner.push_back(static_cast<int>(b));
    }
  const auto nd = static_cast<Eigen::Index>(yd_offsets.size());
  const auto m_in = static_cast<Eigen::Index>(in.size()), p = static_cast<Eigen::Index>(out.size());

  // The continuous part: the user's points, a perturbation at every sampled output the user
  // did not open (readers see the hold's value), every sampled output cut (its driver is the
  // block's discrete state), the sampled blocks' inputs and outputs measured.
  std::vector<AnalysisPoint> core_in(in), core_out(out);
  std::vector<int> core_open(opened), inject_column(yd_offsets.size(), -1);
  for (Eigen::Index e = 0; e < nd; ++e) {
    const int o = yd_offsets[e];
    core_open.push_back(o);
    if (user_opened[o]) continue;
    inject_column[e] = static_cast<int>(core_in.size());
    core_in.push_back({o, "yd"});
  }
  std::vector<int> ud_offsets;
  for (const Sampled& s : blocks)
    for (int o : s.inputs) {
      ud_offsets.push_back(o);
      core_out.push_back({o, "ud"});
    }
  for (int o : yd_offsets) core_out.push_back({o, "yd driver"});
  const auto r = static_cast<Eigen::Index>(ud_offsets.size());
  std::vector<double> point(ev_.x.begin(), ev_.x.begin() + m.num_states());
  const LinearModel core = continuous_model_here(core_in, core_out, core_open, how.pade_order);
  const auto nc = static_cast<Eigen::Index>(core.states.size());
  const Matrix A = from_rows(core.A, nc, nc), B = from_rows(core.B, nc, core_in.size()),
               C = from_rows(core.C, core_out.size(), nc),
               D = from_rows(core.D, core_out.size(), core_in.size());

  // A sampled block's output must stay put between its hits: its driver's continuous tangent
  // (what the cut hides) is zero.
  const double scale = std::max({1.0, largest(C), largest(D)});
  for (Eigen::Index e = 0; e < nd; ++e) {
    const Eigen::Index row = p + r + e;
    // (Eigen's row of a matrix without columns offsets a null pointer: empty parts skipped.)
    if ((nc > 0 && largest(C.row(row)) > 1e-9 * scale) ||
        (D.cols() > 0 && largest(D.row(row)) > 1e-9 * scale))
      throw DiagramError("linearize: " + blocks[yd_owner[e]].who +
                             ": its output moves between its sample hits (it reads continuous "
                             "signals directly), which a sampled-data model cannot hold",
                         "make its outputs functions of its discrete states only");
  }

  // The continuous part with inputs [w; yd] (every yd, injected or not) and outputs [y; ud].
  StateSpaceMatrices part;
  part.A = A;
  part.B = Matrix::Zero(nc, m_in + nd);
  part.C = C.topRows(p + r);
  part.D = Matrix::Zero(p + r, m_in + nd);
  part.B.leftCols(m_in) = B.leftCols(m_in);
  part.D.leftCols(m_in) = D.topLeftCorner(p + r, m_in);
  for (Eigen::Index e = 0; e < nd; ++e) {
    if (inject_column[e] < 0) continue;
    part.B.col(m_in + e) = B.col(inject_column[e]);
    part.D.col(m_in + e) = D.col(inject_column[e]).head(p + r);
  }
  // What the user's points at an element o add where the cut hides them: the injections there.
  auto injected_at = [&](int o, Eigen::Index row) {
    for (Eigen::Index j = 0; j < m_in; ++j)
      if (in[j].offset == o) part.D(row, j) += 1.0;
  };
  for (Eigen::Index i = 0; i < p; ++i) {  // an output at a sampled block's: the block's value
    const int o = out[i].offset, e = yd_index[o];
    if (e < 0) continue;
    part.D(i, m_in + e) += 1.0;
    if (!user_opened[o]) injected_at(o, i);
  }
  for (Eigen::Index k = 0; k < r; ++k) {  // what a sampled block reads at a cut element
    const int o = ud_offsets[k], e = yd_index[o];
    if (!user_opened[o] && e < 0) continue;
    const Eigen::Index row = p + k;
    if (part.C.cols() > 0) part.C.row(row).setZero();
    if (part.D.cols() > 0) part.D.row(row).setZero();
    injected_at(o, row);
    if (!user_opened[o]) part.D(row, m_in + e) = 1.0;
  }
  if (Ts > 0) part = c2d(part, Ts, conversion, "the continuous part of the diagram");

  // The sampled blocks in the model's time base.
  ev_.set_frame(core.t, point.data());
  if (!ev_.eval_outputs(false)) {
    if (!ev_.nonfinite.empty()) ev_.nonfinite.raise();
    throw SolverError("linearize: a value is not finite at t = " + fmt_time(core.t), "", core.t);
  }
  for (Sampled& s : blocks) {
    local_model(ev_, s);
    s.local = Ts > 0 ? resample(s.local, s.period, Ts, conversion, s.who)
                     : d2c(s.local, s.period, conversion, s.who);
  }
  const Matrix Az = block_diagonal(blocks, &StateSpaceMatrices::A),
               Bz = block_diagonal(blocks, &StateSpaceMatrices::B),
               Cz = block_diagonal(blocks, &StateSpaceMatrices::C),
               Dz = block_diagonal(blocks, &StateSpaceMatrices::D);
  const Eigen::Index nz = Az.rows();

  // Connected (see the top of the file).
  const Matrix Bw = piece(part.B, 0, 0, nc, m_in), By = piece(part.B, 0, m_in, nc, nd);
  const Matrix Cy = piece(part.C, 0, 0, p, nc), Dyw = piece(part.D, 0, 0, p, m_in),
               Dyy = piece(part.D, 0, m_in, p, nd);
  const Matrix Cu = piece(part.C, p, 0, r, nc), Duw = piece(part.D, p, 0, r, m_in),
               Duy = piece(part.D, p, m_in, r, nd);
  Matrix Yx = Dz * Cu, Yz = Cz, Yw = Dz * Duw;
  if (nd > 0) {
    Eigen::FullPivLU<Matrix> lu(Matrix::Identity(nd, nd) - Dz * Duy);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible())
      throw DiagramError(
          "linearize: the sampled blocks pass their inputs through to their "
          "outputs around a loop without delay",
          "put a UnitDelay in the loop");
    // Eigen's triangular solve of a right-hand side without columns reads a null pointer.
    for (Matrix* rhs : {&Yx, &Yz, &Yw})
      if (rhs->cols() > 0) *rhs = lu.solve(*rhs);
  }
  const Matrix Ux = Cu + Duy * Yx, Uz = Duy * Yz, Uw = Duw + Duy * Yw;
  Matrix Acl(nc + nz, nc + nz), Bcl(nc + nz, m_in), Ccl(p, nc + nz), Dcl(p, m_in);
  Acl << part.A + By * Yx, By * Yz, Bz * Ux, Az + Bz * Uz;
  Bcl << Bw + By * Yw, Bz * Uw;
  Ccl << Cy + Dyy * Yx, Dyy * Yz;
  Dcl = Dyw + Dyy * Yw;

  LinearModel lm;
  lm.t = core.t;
  lm.sample_time = Ts;
  lm.method = conversion_name(conversion);
  lm.states = core.states;
  lm.x = core.x;
  lm.dx = core.dx;
  for (const Sampled& s : blocks) {
    lm.states.insert(lm.states.end(), s.states.begin(), s.states.end());
    lm.x.insert(lm.x.end(), s.z.begin(), s.z.end());
    lm.dx.insert(lm.dx.end(), s.dz.begin(), s.dz.end());
  }
  lm.inputs.assign(core.inputs.begin(), core.inputs.begin() + m_in);
  lm.outputs.assign(core.outputs.begin(), core.outputs.begin() + p);
  lm.u.assign(core.u.begin(), core.u.begin() + m_in);
  lm.y.assign(core.y.begin(), core.y.begin() + p);
  to_rows(Acl, lm.A);
  to_rows(Bcl, lm.B);
  to_rows(Ccl, lm.C);
  to_rows(Dcl, lm.D);
  return lm;
}

}  // namespace blocksim::sim
