// Conversions between time bases (discretize.hpp): matrix exponential and logarithm from
// Eigen's MatrixFunctions (scaling and squaring with Pade approximants; inverse scaling and
// squaring through a Schur decomposition), the bilinear transform by LU solves.
#include "discretize.hpp"

#include <cmath>
#include <complex>
#include <unsupported/Eigen/MatrixFunctions>

#include "blocksim/errors.hpp"

namespace blocksim::sim {
namespace {

using Matrix = Eigen::MatrixXd;

std::string pole_text(std::complex<double> z) {
  if (std::fabs(z.imag()) <= 1e-12 * std::max(1.0, std::abs(z)))
    return "z = " + format_number(z.real());
  return "z = " + format_number(z.real()) + (z.imag() < 0 ? " - " : " + ") +
         format_number(std::fabs(z.imag())) + "i";
}

// [A B; 0 I] (discrete) or [A B; 0 0] (continuous, `identity` false), n + m square.
Matrix augmented(const Matrix& A, const Matrix& B, bool identity) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, m) = B;
  if (identity) M.bottomRightCorner(m, m).setIdentity();
  return M;
}

StateSpaceMatrices split(const Matrix& M, const StateSpaceMatrices& s) {
  const Eigen::Index n = s.A.rows(), m = s.B.cols();
  return {M.topLeftCorner(n, n), M.topRightCorner(n, m), s.C, s.D};
}

void check_finite(const StateSpaceMatrices& s, const std::string& who, const char* what) {
  if (s.A.allFinite() && s.B.allFinite() && s.C.allFinite() && s.D.allFinite()) return;
  throw DiagramError("linearize: " + who + ": its " + what + " is not finite",
                     "the model is too stiff for this sample time, or ill-conditioned");
}

// The LU of M, or a DiagramError naming the pole of `poles_of` nearest `pole`, which makes M
// singular.
Eigen::FullPivLU<Matrix> invertible(const Matrix& M, const Matrix& poles_of, double pole,
                                    const std::string& who, const std::string& what) {
  Eigen::FullPivLU<Matrix> lu(M);
  lu.setThreshold(1e-12);
  if (lu.isInvertible()) return lu;
  const Eigen::VectorXcd poles = poles_of.eigenvalues();  // the one nearest `pole`
  std::complex<double> nearest = pole;
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    if (i == 0 || std::abs(poles[i] - pole) < std::abs(nearest - pole)) nearest = poles[i];
  throw DiagramError("linearize: " + who + ": " + what + " (a pole at " + pole_text(nearest) + ")",
                     "use method zoh instead of tustin, or another sample time");
}

}  // namespace

Conversion parse_conversion(const std::string& method) {
  if (method == "zoh") return Conversion::Zoh;
  if (method == "tustin") return Conversion::Tustin;
  throw ParamError("method", "must be zoh or tustin, got \"" + method.substr(0, 40) + "\"",
                   "zoh (a zero-order hold, Simulink's default) or tustin (the bilinear "
                   "transform)");
}

const char* conversion_name(Conversion how) { return how == Conversion::Zoh ? "zoh" : "tustin"; }

StateSpaceMatrices c2d(const StateSpaceMatrices& s, double T, Conversion how,
                       const std::string& who) {
  const Eigen::Index n = s.A.rows();
  if (n == 0) return s;
  StateSpaceMatrices d;
  if (how == Conversion::Zoh) {
    const Matrix E = (augmented(s.A, s.B, false) * T).exp();
    d = split(E, s);
  } else {
    const Matrix I = Matrix::Identity(n, n);
    const Matrix P = invertible(I - 0.5 * T * s.A, s.A, 2.0 / T, who,
                                "the bilinear transform does not exist at this sample time")
                         .inverse();
    d.A = P * (I + 0.5 * T * s.A);
    d.B = P * s.B * T;
    d.C = s.C * P;
    d.D = s.D + 0.5 * s.C * d.B;
  }
  check_finite(d, who, "discretisation");
  return d;
}

StateSpaceMatrices d2c(const StateSpaceMatrices& s, double T, Conversion how,
                       const std::string& who) {
  const Eigen::Index n = s.A.rows();
  if (n == 0) return s;
  StateSpaceMatrices c;
  if (how == Conversion::Zoh) {
    const Eigen::VectorXcd poles = s.A.eigenvalues();
    for (Eigen::Index i = 0; i < poles.size(); ++i) {
      const std::complex<double> z = poles[i];
      const bool real = std::fabs(z.imag()) <= 1e-9 * std::max(1.0, std::abs(z));
      if (std::abs(z) <= 1e-9 || (real && z.real() <= 0))
        throw DiagramError("linearize: " + who + ": a pole at " + pole_text(z) +
                               " has no continuous-time equivalent by zoh (it has no real "
                               "logarithm)",
                           "linearise with sample_time equal to its period (or a multiple), "
                           "or with method tustin");
    }
    const Matrix M = augmented(s.A, s.B, true);
    const Matrix L = M.log();
    // The principal logarithm, checked: expm(L) must give M back.
    if (!L.allFinite() || (Matrix(L.exp()) - M).norm() > 1e-8 * std::max(1.0, M.norm()))
      throw DiagramError("linearize: " + who +
                             ": the matrix logarithm of its update is "
                             "inaccurate (poles too close to z = 0)",
                         "linearise with sample_time equal to its period, or with method "
                         "tustin");
    c = split(L / T, s);
  } else {
    const Matrix I = Matrix::Identity(n, n);
    const Matrix Q =
        invertible(I + s.A, s.A, -1.0, who, "no continuous-time equivalent by tustin").inverse();
    c.A = (2.0 / T) * Q * (s.A - I);
    c.B = (2.0 / T) * Q * s.B;
    c.C = 2.0 * s.C * Q;
    c.D = s.D - s.C * Q * s.B;
  }
  check_finite(c, who, "continuous-time equivalent");
  return c;
}

StateSpaceMatrices resample(const StateSpaceMatrices& s, double from, double to, Conversion how,
                            const std::string& who) {
  const double ratio = to / from, whole = std::round(ratio);
  if (std::fabs(ratio - 1.0) <= 1e-9) return s;
  if (s.A.rows() == 0) return s;
  if (how == Conversion::Zoh && whole >= 1 && std::fabs(ratio - whole) <= 1e-9 * ratio) {
    // N updates with the input held: [A B; 0 I]^N by repeated squaring.
    Matrix base = augmented(s.A, s.B, true), power = Matrix::Identity(base.rows(), base.cols());
    for (long long e = static_cast<long long>(whole); e > 0; e >>= 1) {
      if (e & 1) power = power * base;
      if (e > 1) base = base * base;
    }
    StateSpaceMatrices r = split(power, s);
    check_finite(r, who, "update over the sample time");
    return r;
  }
  return c2d(d2c(s, from, how, who), to, how, who);
}

}  // namespace blocksim::sim
