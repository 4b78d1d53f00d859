// The largest push the linear inverted pendulum (LIP, control/lip_step_planner.h) can
// recover from on fixed footholds: a capturability bound (Koolen, Pratt et al.) with the
// footholds given by the stones instead of chosen freely.
//
// Model, per horizontal axis (the axes share only the step timing). ξ = c + ċ/ω obeys
//   ξ̇ = ω(ξ − z) + F/(mω),   ω = √(g/z0),
// z the centre of pressure (CoP), F a push on the centre of mass. Steps k = 0, 1, …
// stand on footholds P_k + δ_k, P_k the stone's target, |δ_k| ≤ w (the window; δ_0 = 0:
// the pushed step's stance foot has landed). Step k is a single support of T ∈ [T−, T+]
// with z ∈ P_k + δ_k ± a, then a double support of T_d ∈ [T_d−, T_d+] with z anywhere
// between both soles' CoP ranges (their convex hull).
//
// 1. Over a time τ with z held at a constant ζ:  ξ(τ) = ζ + (ξ(0) − ζ)·e^{ωτ}.
//    ξ(τ) is affine in z(·) with a positive kernel, ξ(τ) = e^{ωτ}ξ(0) − ω∫e^{ω(τ−t)}z(t)dt,
//    so its least (greatest) value over the CoP choices is at z = its upper (lower) bound
//    throughout. With z fixed, ξ(τ) is monotone in τ, so over the durations the extremes
//    lie at the corners of [T−, T+] × [T_d−, T_d+]. Relative to the nominal targets the
//    windows only widen the CoP bounds: a → a + w on every foothold but the first.
// 2. With s_k = ξ − P_k at the start of step k's single support, the reachable s_{k+1}
//    form an interval [m_k(s), M_k(s)] (the image of a connected set), m_k and M_k are
//    increasing in s, so the states from which the gait can go on, the viable set V_k,
//    are an interval [lo_k, hi_k]:
//      hi_k = max over the corners of the s solving m_corner(s) = hi_{k+1},
//      lo_k = min over the corners of the s solving M_corner(s) = lo_{k+1}.
//    It is computed backwards from the last foothold, where the robot must stop over its
//    sole (V = ±(a + w), the 0-step capture region), over the given steps followed by
//    `tail_steps` nominal ones; each step backwards shrinks the terminal's influence by
//    e^{−ω(T + T_d)} (about 0.2), so the first intervals are those of an endless course.
// 3. The push: a force J/d along the unit vector e for d seconds from t_e into the single
//    support of step 0, whose unpushed ξ is the nominal periodic gait's (NominalDcmOffset,
//    z = 0 until then): ξ_p = P_0 + s_nom·e^{ωt_e}. Linearity: at the end τ of step 0's
//    double support (τ ≥ t_e + d) the push has added
//      Δ(τ) = J·e·(e^{ω(τ−t_e)} − e^{ω(τ−t_e−d)}) / (m ω² d)
//    whatever the CoP did. For each remaining single-support time T' and double support
//    T_d (a grid), each axis needs [m_0 + Δ, M_0 + Δ] ∩ V_1 ≠ ∅, which is linear in J:
//    an interval of J per axis, their intersection per timing, and the bound is the
//    largest J of any timing. The timings keep the push inside step 0 (T' + T_d ≥ d).
// The bound is of the LIP: a robot with upper-body angular momentum can exceed it.
// Pure Eigen: no MuJoCo.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "control/lip_step_planner.h"

namespace stonewalk {

struct PushBoundSettings {
  LipGait gait;           // z0, g, the CoP limit a (zmp_limit), the nominal T and T_d
  double mass = 79.5;     // m [kg]
  double window = 0.025;  // w: each later foothold may move ±w per axis [m]
  double single_shortest = 0.40, single_longest = 0.65;  // [T−, T+] [s]
  double double_shortest = 0.04, double_longest = 0.16;  // [T_d−, T_d+] [s]
  int tail_steps = 12;                                   // nominal steps after the given ones
  int timing_samples = 201;  // grid of step 0's single-support durations (and /4 for T_d)
};

struct DcmInterval {
  double lo = 0.0;  // ξ − P_k at the start of single support [m]
  double hi = 0.0;
};

// V_k for k = 0..steps.size() (the last is the stop over the final foothold) along one
// axis (0: x, 1: y) of the steps P_{k+1} − P_k given, followed by the tail steps; on
// foothold k = 0 the CoP bound is a, on the others a + w. An empty interval has lo > hi.
std::vector<DcmInterval> ViableDcmIntervals(const PushBoundSettings& settings, int axis,
                                            const std::vector<Eigen::Vector2d>& steps);

struct PushCase {
  // P_{k+1} − P_k from the pushed step's stance foothold on (at least one) [m].
  std::vector<Eigen::Vector2d> steps;
  double elapsed = 0.0;                 // t_e: single-support time before the push begins [s]
  double duration = 0.1;                // d [s]
  Eigen::Vector2d direction{1.0, 0.0};  // e, a unit vector (world x forward, y left)
};

struct PushBound {
  double impulse = 0.0;         // the largest recoverable J [N·s]; 0 when none is
  int limiting_axis = -1;       // the axis whose condition sets it (−1: none recoverable)
  double single_support = 0.0;  // T = t_e + T' of the timing that reaches it [s]
  double double_support = 0.0;  // its T_d [s]
};

// The largest J the pendulum recovers from (3. above). Steps after `push.steps` are the
// nominal ones (gait.step_length, ±gait.step_width alternating).
PushBound MaxRecoverableImpulse(const PushBoundSettings& settings, const PushCase& push);

// Δ(τ)/J along e: the ξ shift per unit impulse at time τ after the push began (τ ≥ d).
double PushDcmGain(const PushBoundSettings& settings, double duration, double tau);

// The nominal steps that follow `last` (alternating y), `count` of them.
std::vector<Eigen::Vector2d> NominalSteps(const LipGait& gait, const Eigen::Vector2d& last,
                                          int count);

}  // namespace stonewalk
