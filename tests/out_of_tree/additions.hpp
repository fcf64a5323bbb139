#pragma once
// The held-out project's additions to tcbench.

namespace vdp {

/// "van-der-pol": x1' = x2, x2' = mu (1 - x1^2) x2 - x1 + u, |x| <= 3, |u| <= 2, Q = I, R = 0.1.
/// "van-der-pol-broken": the same with dynamics that are NaN once x1 > 1.9 (a model bug).
void register_van_der_pol();
/// "lyapunov-quadratic": V_f = x'Px for the closed loop of a detuned LQR gain.
void register_lyapunov_quadratic();

/// Everything, with the program's name and version.
void setup();

}  // namespace vdp
