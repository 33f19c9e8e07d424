// Conversions of linear time-invariant models x' = A x + B u, y = C x + D u between time bases
// (internal to linearisation, linearize_sampled.cpp). T is the period of the discrete model.
//
//   c2d, zoh:     [Ad Bd; 0 I] = expm([A B; 0 0] T),  Cd = C, Dd = D
//                 (exact when the input is held over each period, as a hold's output is)
//   c2d, tustin:  s = (2/T)(z - 1)/(z + 1); with P = (I - A T/2)^-1 (scipy's "bilinear"):
//                 Ad = P (I + A T/2), Bd = P B T, Cd = C P, Dd = D + C Bd / 2
//   d2c, zoh:     [A B; 0 0] = logm([Ad Bd; 0 I]) / T (the principal logarithm: no pole of Ad on
//                 the non-positive real axis, z = 0 included), C = Cd, D = Dd
//   d2c, tustin:  Q = (I + Ad)^-1 (no pole at z = -1): A = (2/T) Q (Ad - I), B = (2/T) Q Bd,
//                 C = 2 Cd Q, D = Dd - Cd Q Bd
//   resample from period T1 to T2: zoh with T2 / T1 = N an integer: [Ad Bd; 0 I]^N (N updates
//                 with the input held; no logarithm, so a pole at z = 0 is fine); otherwise d2c
//                 at T1, then c2d at T2 (Simulink's rate conversion).
#pragma once

#include <Eigen/Dense>
#include <string>

namespace blocksim::sim {

struct StateSpaceMatrices {
  Eigen::MatrixXd A, B, C, D;
};

enum class Conversion { Zoh, Tustin };

// "zoh" or "tustin"; ParamError("method", ...) for anything else.
Conversion parse_conversion(const std::string& method);
const char* conversion_name(Conversion how);

// `who` names what is converted in the DiagramError thrown when a conversion does not exist
// (a pole the method cannot map), e.g. "block \"pid\" (type Pid)".
StateSpaceMatrices c2d(const StateSpaceMatrices& s, double T, Conversion how,
                       const std::string& who);
StateSpaceMatrices d2c(const StateSpaceMatrices& s, double T, Conversion how,
                       const std::string& who);
StateSpaceMatrices resample(const StateSpaceMatrices& s, double from, double to, Conversion how,
                            const std::string& who);

}  // namespace blocksim::sim
