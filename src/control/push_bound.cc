#include "control/push_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stonewalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The CoP bounds of step k along one axis, relative to P_k: single support ±A_k, the double
// support the hull of ±A_k and d ± A_{k+1} (d = P_{k+1} − P_k).
struct CopBounds {
  double single_lo, single_hi, double_lo, double_hi;
};

CopBounds Bounds(double a_k, double a_next, double d) {
  return {-a_k, a_k, std::min(-a_k, d - a_next), std::max(a_k, d + a_next)};
}

// s' = ξ − P_{k+1} at the end of the double support from s = ξ − P_k, with the CoP held at
// zs then zd: s' = E_d(E(s − zs) + zs − zd) + zd − d (1. in the header, twice).
double StepEnd(double s, double E, double Ed, double zs, double zd, double d) {
  return Ed * (E * (s - zs) + zs - zd) + zd - d;
}

// The s whose StepEnd is `end`.
double StepStart(double end, double E, double Ed, double zs, double zd, double d) {
  return ((end + d - zd) / Ed - zs + zd) / E + zs;
}

}  // namespace

double PushDcmGain(const PushBoundSettings& settings, double duration, double tau) {
  const double w = settings.gait.omega();
  if (duration < 1e-9) return std::exp(w * tau) / (settings.mass * w);  // an impulse: J/(mω)
  return (std::exp(w * tau) - std::exp(w * (tau - duration))) / (settings.mass * w * w * duration);
}

std::vector<Eigen::Vector2d> NominalSteps(const LipGait& gait, const Eigen::Vector2d& last,
                                          int count) {
  std::vector<Eigen::Vector2d> steps;
  Eigen::Vector2d step = last;
  for (int i = 0; i < count; ++i) {
    step = NominalNextStep(gait, step);
    steps.push_back(step);
  }
  return steps;
}

std::vector<DcmInterval> ViableDcmIntervals(const PushBoundSettings& settings, int axis,
                                            const std::vector<Eigen::Vector2d>& steps) {
  const double w = settings.gait.omega();
  const double a = settings.gait.zmp_limit[axis];
  const double a_window = a + settings.window;
  const size_t n = steps.size();
  std::vector<DcmInterval> v(n + 1);
  v[n] = {-a_window, a_window};  // stop over the last foothold: the 0-step capture region
  const double E[2] = {std::exp(w * settings.single_shortest),
                       std::exp(w * settings.single_longest)};
  const double Ed[2] = {std::exp(w * settings.double_shortest),
                        std::exp(w * settings.double_longest)};
  for (size_t k = n; k-- > 0;) {
    const DcmInterval next = v[k + 1];
    if (next.lo > next.hi) {
      v[k] = next;  // nothing viable after: nothing before
      continue;
    }
    const double d = steps[k][axis];
    const CopBounds z = Bounds(k == 0 ? a : a_window, a_window, d);
    double hi = -kInf, lo = kInf;
    for (double e : E) {
      for (double ed : Ed) {
        hi = std::max(hi, StepStart(next.hi, e, ed, z.single_hi, z.double_hi, d));
        lo = std::min(lo, StepStart(next.lo, e, ed, z.single_lo, z.double_lo, d));
      }
    }
    v[k] = {lo, hi};
  }
  return v;
}

PushBound MaxRecoverableImpulse(const PushBoundSettings& settings, const PushCase& push) {
  const LipGait& gait = settings.gait;
  const double w = gait.omega();
  std::vector<Eigen::Vector2d> steps = push.steps;
  const std::vector<Eigen::Vector2d> tail = NominalSteps(gait, steps.back(), settings.tail_steps);
  steps.insert(steps.end(), tail.begin(), tail.end());
  // Where the unpushed pendulum is at the push: the periodic gait of the first step.
  const Eigen::Vector2d xi_push = NominalDcmOffset(gait, steps[0]) * std::exp(w * push.elapsed);
  DcmInterval next[2];
  CopBounds cop[2];
  for (int axis = 0; axis < 2; ++axis) {
    next[axis] = ViableDcmIntervals(settings, axis, steps)[1];
    cop[axis] =
        Bounds(gait.zmp_limit[axis], gait.zmp_limit[axis] + settings.window, steps[0][axis]);
  }
  PushBound best;
  const int samples = std::max(settings.timing_samples, 2);
  const int double_samples = std::max(samples / 4, 2);
  const double rest_lo = std::max(settings.single_shortest - push.elapsed, 0.0);
  const double rest_hi = settings.single_longest - push.elapsed;
  if (rest_hi < 0.0) return best;  // the push comes after the longest single support
  for (int i = 0; i < samples; ++i) {
    const double rest = rest_lo + (rest_hi - rest_lo) * i / (samples - 1);
    for (int j = 0; j < double_samples; ++j) {
      const double ds =
          settings.double_shortest +
          (settings.double_longest - settings.double_shortest) * j / (double_samples - 1);
      if (rest + ds < push.duration) continue;  // the push would reach into step 1
      const double gain = PushDcmGain(settings, push.duration, rest + ds);
      const double E = std::exp(w * rest), Ed = std::exp(w * ds);
      double j_lo = 0.0, j_hi = kInf;
      int limiting = -1;
      for (int axis = 0; axis < 2; ++axis) {
        const CopBounds& z = cop[axis];
        const double d = steps[0][axis];
        // m_0, M_0: the least and greatest s_1 without the push (z at its upper, lower bound).
        const double least = StepEnd(xi_push[axis], E, Ed, z.single_hi, z.double_hi, d);
        const double most = StepEnd(xi_push[axis], E, Ed, z.single_lo, z.double_lo, d);
        const double slope = push.direction[axis] * gain;  // ∂s_1/∂J
        double lower = -kInf, upper = kInf;
        if (std::abs(slope) < 1e-12) {
          if (least > next[axis].hi || most < next[axis].lo) upper = -kInf;
        } else if (slope > 0.0) {
          lower = (next[axis].lo - most) / slope;
          upper = (next[axis].hi - least) / slope;
        } else {
          lower = (next[axis].hi - least) / slope;
          upper = (next[axis].lo - most) / slope;
        }
        j_lo = std::max(j_lo, lower);
        if (upper < j_hi) {
          j_hi = upper;
          limiting = axis;
        }
      }
      if (j_lo <= j_hi && j_hi > best.impulse) {
        best = {j_hi, limiting, push.elapsed + rest, ds};
      } else if (j_lo <= j_hi && best.limiting_axis < 0) {
        best = {std::max(j_hi, 0.0), limiting, push.elapsed + rest, ds};
      }
    }
  }
  return best;
}

}  // namespace stonewalk
