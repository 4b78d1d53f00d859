// The time-based hip path of the output tracker (control/virtual_constraints.h,
// DomainReference::hip_path): the velocity output y1 = δṗ_hip − ḃ(τ) − k(b(τ) − δp_hip)
// follows the hip Bézier b, its drift carries −b̈ − k(ḃ − δṗ_hip), past τ = 1 the hip holds
// b(1), and the reference is refused with a state-based phase or a wrong size; a
// same-sized reference replaces the old in place. With an overrun, the outputs past τ = 1
// go on along the curves' end tangents and then hold; with a state-based phase and an
// underrun, a hip behind τ = 0 follows the start tangents back, at a rate continuous
// across τ = 0. With a state-based phase and a desired hip velocity v(τ)
// (DomainReference::hip_velocity) y1 = δṗ_hip − v(τ). With a monotone phase, τ holds where
// the hip was furthest in the domain while it falls back.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "control/bezier.h"
#include "control/virtual_constraints.h"
#include "core/allocation_counter.h"

namespace stonewalk {
namespace {

constexpr int kNv = 4, kNu = 3;

GaitReference HipPathReference(double duration) {
  GaitReference r;
  r.vd = 0.0;
  r.phase = PhaseSource::kTime;
  r.hip_position_gain = 2.0;
  for (Domain d : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    DomainReference& ref = r.domains[static_cast<size_t>(d)];
    ref.alpha = Eigen::MatrixXd::Zero(OutputCount(d), 8);
    ref.hip_path.resize(8);
    ref.hip_path << -0.20, -0.18, -0.12, -0.05, 0.02, 0.09, 0.14, 0.16;
    ref.duration = duration;
  }
  return r;
}

// Constrained dynamics with q̈ = 0 whatever the input.
ConstrainedDynamicsResult StillDynamics() {
  ConstrainedDynamicsResult dynamics;
  dynamics.qacc_offset = Eigen::VectorXd::Zero(kNv);
  dynamics.qacc_gain = Eigen::MatrixXd::Zero(kNv, kNu);
  return dynamics;
}

// A state-based reference: both domains' phase over [hip_start, hip_start + span], zero
// double-support curves, and single-support curves with distinct, curved rows.
GaitReference HipPhaseReference(double hip_start, double span) {
  GaitReference reference;
  reference.phase = PhaseSource::kHipPosition;
  for (DomainReference& d : reference.domains) {
    d.hip_start = hip_start;
    d.hip_end = hip_start + span;
  }
  reference.domains[0].alpha = Eigen::MatrixXd::Zero(OutputCount(Domain::kDoubleSupport), 8);
  Eigen::MatrixXd& alpha = reference.domains[static_cast<size_t>(Domain::kSingleSupport)].alpha;
  alpha.resize(OutputCount(Domain::kSingleSupport), 8);
  for (int i = 0; i < alpha.rows(); ++i) {
    for (int j = 0; j < 8; ++j) alpha(i, j) = 0.1 * (i + 1) * j - 0.03 * j * j + 0.01 * i;
  }
  return reference;
}

TEST(OutputTracker, VelocityOutputFollowsTheHipPath) {
  const double duration = 0.5, t = 0.2, hip = -0.03, hip_rate = 0.55, hip_acc = 1.5;
  const GaitReference reference = HipPathReference(duration);
  OutputTracker tracker(reference, kNv, kNu, 0.1);
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kSingleSupport);
  actual.hip_position = hip;
  actual.hip_jacobian(0) = 1.0;  // δp_hip is the first coordinate
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  qvel(0) = hip_rate;
  ConstrainedDynamicsResult dynamics;
  dynamics.qacc_offset = Eigen::VectorXd::Zero(kNv);
  dynamics.qacc_offset(0) = hip_acc;
  dynamics.qacc_gain = Eigen::MatrixXd::Zero(kNv, kNu);
  dynamics.qacc_gain(0, 1) = 0.7;
  const OutputDynamics& out =
      tracker.Update(Domain::kSingleSupport, true, t, 0.0, actual, qvel, dynamics);

  const Bezier path(Eigen::MatrixXd(reference.domains[1].hip_path));
  const BezierValue b = path.Evaluate(t / duration);
  const double k = reference.hip_position_gain, tau_dot = 1.0 / duration;
  const double desired = b.value(0), desired_rate = b.first(0) * tau_dot;
  const double desired_acc = b.second(0) * tau_dot * tau_dot;
  EXPECT_NEAR(out.eta(0), hip_rate - desired_rate - k * (desired - hip), 1e-12);
  EXPECT_NEAR(out.drift(0), hip_acc - desired_acc - k * (desired_rate - hip_rate), 1e-12);
  EXPECT_NEAR(out.A(0, 1), 0.7, 1e-15);

  // Past the end of the domain the hip is asked to stay at b(1).
  const OutputDynamics& late =
      tracker.Update(Domain::kSingleSupport, false, 2 * duration, 0.0, actual, qvel, dynamics);
  const double end = reference.domains[1].hip_path(7);
  EXPECT_NEAR(late.eta(0), hip_rate - k * (end - hip), 1e-12);
}

TEST(OutputTracker, VelocityOutputFollowsTheDesiredHipVelocityOfAStateBasedGait) {
  // τ = (δp_hip − start)/span; y1 = δṗ_hip − v(τ) with v a Bézier, so ẏ1 = δp̈_hip − v′(τ)τ̇
  // (τ̇ = δṗ_hip/span, a velocity term in L_f y1; A unchanged).
  GaitReference reference;
  reference.phase = PhaseSource::kHipPosition;
  reference.vd = 0.6;
  for (Domain d : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    DomainReference& ref = reference.domains[static_cast<size_t>(d)];
    ref.alpha = Eigen::MatrixXd::Zero(OutputCount(d), 8);
    ref.hip_start = -0.35;
    ref.hip_end = -0.10;
    ref.hip_velocity.resize(8);
    ref.hip_velocity << 0.9, 0.8, 0.5, 0.4, 0.45, 0.6, 0.7, 0.72;
  }
  EXPECT_NO_THROW(ValidateGaitReference(reference));
  const double hip = -0.2, hip_rate = 0.55, hip_acc = 1.5, span = 0.25;
  OutputTracker tracker(reference, kNv, kNu, 0.1);
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kSingleSupport);
  actual.hip_position = hip;
  actual.hip_jacobian(0) = 1.0;
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  qvel(0) = hip_rate;
  ConstrainedDynamicsResult dynamics = StillDynamics();
  dynamics.qacc_offset(0) = hip_acc;
  dynamics.qacc_gain(0, 2) = -0.4;
  const OutputDynamics& out =
      tracker.Update(Domain::kSingleSupport, true, 0.0, 0.0, actual, qvel, dynamics);
  const BezierValue v =
      Bezier(Eigen::MatrixXd(reference.domains[1].hip_velocity)).Evaluate((hip + 0.35) / span);
  EXPECT_NEAR(out.eta(0), hip_rate - v.value(0), 1e-12);
  EXPECT_NEAR(out.drift(0), hip_acc - v.first(0) * hip_rate / span, 1e-12);
  EXPECT_NEAR(out.A(0, 2), -0.4, 1e-15);
  // Past τ = 1 the desired velocity holds v(1), at rest.
  actual.hip_position = 0.0;
  const OutputDynamics& late =
      tracker.Update(Domain::kSingleSupport, false, 0.1, 0.0, actual, qvel, dynamics);
  EXPECT_NEAR(late.eta(0), hip_rate - 0.72, 1e-12);
  EXPECT_NEAR(late.drift(0), hip_acc, 1e-12);
  // Without hip_velocity, y1 = δṗ_hip − vd.
  GaitReference constant = reference;
  for (DomainReference& d : constant.domains) d.hip_velocity.resize(0);
  tracker.SetReference(constant);
  const OutputDynamics& plain =
      tracker.Update(Domain::kSingleSupport, true, 0.2, 0.0, actual, qvel, dynamics);
  EXPECT_NEAR(plain.eta(0), hip_rate - 0.6, 1e-12);
  // A time-based phase or a wrong size is refused.
  GaitReference timed = HipPathReference(0.5);
  timed.domains[0].hip_velocity = reference.domains[0].hip_velocity;
  EXPECT_THROW(ValidateGaitReference(timed), std::invalid_argument);
  GaitReference short_velocity = reference;
  short_velocity.domains[1].hip_velocity.resize(3);
  EXPECT_THROW(ValidateGaitReference(short_velocity), std::invalid_argument);
}

TEST(OutputTracker, PastTheEndTheOutputsGoOnAlongTheEndTangentsForTheOverrun) {
  const double duration = 0.5, overrun = 0.2;
  GaitReference reference = HipPathReference(duration);
  DomainReference& single = reference.domains[static_cast<size_t>(Domain::kSingleSupport)];
  for (int i = 0; i < single.alpha.rows(); ++i) {
    for (int j = 0; j < 8; ++j) single.alpha(i, j) = 0.1 * (i + 1) * j * j - 0.05 * i;
  }
  single.overrun = overrun;
  OutputTracker tracker(reference, kNv, kNu, 0.1);
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kSingleSupport);
  const Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  const ConstrainedDynamicsResult dynamics = StillDynamics();
  tracker.Update(Domain::kSingleSupport, true, 0.0, 0.0, actual, qvel, dynamics);

  const BezierValue end = Bezier(single.alpha).Evaluate(1.0);
  const int n2 = actual.count;
  const double k = reference.hip_position_gain, hip_end = single.hip_path(7);
  // Halfway through the overrun (τ = 1.1): b(1) + 0.1 b′(1), rate b′(1)/T, no b″ term.
  const OutputDynamics& over = tracker.Update(
      Domain::kSingleSupport, false, duration * (1.0 + 0.5 * overrun), 0.0, actual, qvel, dynamics);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(over.desired(i), end.value(i) + 0.5 * overrun * end.first(i), 1e-12) << i;
    EXPECT_NEAR(over.eta(1 + n2 + i), -end.first(i) / duration, 1e-12) << i;
    EXPECT_NEAR(over.drift(1 + i), 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(over.eta(0), -k * hip_end, 1e-12);  // the hip holds b(1) all the same
  // Past the overrun: held where the tangent ended, at rest.
  const OutputDynamics& held =
      tracker.Update(Domain::kSingleSupport, false, 2.0 * duration, 0.0, actual, qvel, dynamics);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(held.desired(i), end.value(i) + overrun * end.first(i), 1e-12) << i;
    EXPECT_NEAR(held.eta(1 + n2 + i), 0.0, 1e-12) << i;
  }
  EXPECT_NEAR(held.eta(0), -k * hip_end, 1e-12);
}

TEST(OutputTracker, BeforeTheStartAStateBasedPhaseGoesBackAlongTheStartTangents) {
  const double hip_start = -0.35, span = 0.25, underrun = 0.2, hip_rate = 0.5;
  GaitReference reference = HipPhaseReference(hip_start, span);
  DomainReference& single = reference.domains[static_cast<size_t>(Domain::kSingleSupport)];
  single.underrun = underrun;
  EXPECT_NO_THROW(ValidateGaitReference(reference));
  OutputTracker tracker(reference, kNv, kNu, 0.1);
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kSingleSupport);
  actual.hip_jacobian(0) = 1.0;
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  qvel(0) = hip_rate;  // τ̇ = 2 /s
  const ConstrainedDynamicsResult dynamics = StillDynamics();
  const int n2 = actual.count;
  const auto at = [&](double tau) -> const OutputDynamics& {
    actual.hip_position = hip_start + tau * span;
    // Past the entry blend (0.1 s), so the outputs are the curves' alone.
    return tracker.Update(Domain::kSingleSupport, false, 1.0, 0.0, actual, qvel, dynamics);
  };
  tracker.Update(Domain::kSingleSupport, true, 0.0, 0.0, actual, qvel, dynamics);
  const BezierValue start = Bezier(single.alpha).Evaluate(0.0);
  const double tau_dot = hip_rate / span;
  // τ = −0.1: b(0) − 0.1 b′(0), moving at b′(0)·τ̇ (the actual outputs are at rest here).
  const OutputDynamics& behind = at(-0.1);
  EXPECT_EQ(behind.tau, 0.0);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(behind.desired(i), start.value(i) - 0.1 * start.first(i), 1e-12) << i;
    EXPECT_NEAR(behind.eta(1 + n2 + i), -start.first(i) * tau_dot, 1e-12) << i;
  }
  // The desired rate is continuous across τ = 0: just after it, b′(τ)·τ̇ with τ small.
  const Eigen::VectorXd rate_behind = at(-1e-6).eta.segment(1 + n2, n2);
  const Eigen::VectorXd rate_ahead = at(1e-6).eta.segment(1 + n2, n2);
  EXPECT_LT((rate_behind - rate_ahead).cwiseAbs().maxCoeff(), 1e-4);
  // Beyond the underrun: held where the tangent ended, at rest.
  const OutputDynamics& held = at(-0.5);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(held.desired(i), start.value(i) - underrun * start.first(i), 1e-12) << i;
    EXPECT_NEAR(held.eta(1 + n2 + i), 0.0, 1e-12) << i;
  }
  // Without an underrun the outputs hold b(0) at rest behind the start: the rate jumps
  // by b′(0)·τ̇ at τ = 0.
  single.underrun = 0.0;
  tracker.SetReference(reference);
  tracker.Update(Domain::kSingleSupport, true, 0.0, 0.0, actual, qvel, dynamics);
  const OutputDynamics& plain = at(-0.1);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(plain.desired(i), start.value(i), 1e-12) << i;
    EXPECT_NEAR(plain.eta(1 + n2 + i), 0.0, 1e-12) << i;
  }
  single.underrun = -0.1;
  EXPECT_THROW(ValidateGaitReference(reference), std::invalid_argument);
}

TEST(OutputTracker, HipPathNeedsATimePhaseAndEightCoefficients) {
  GaitReference reference = HipPathReference(0.5);
  EXPECT_NO_THROW(ValidateGaitReference(reference));
  GaitReference state_phase = reference;
  state_phase.phase = PhaseSource::kHipPosition;
  for (DomainReference& d : state_phase.domains) d.hip_end = d.hip_start + 0.1;
  EXPECT_THROW(ValidateGaitReference(state_phase), std::invalid_argument);
  GaitReference short_path = reference;
  short_path.domains[1].hip_path.resize(5);
  EXPECT_THROW(ValidateGaitReference(short_path), std::invalid_argument);
  GaitReference nan_path = reference;
  nan_path.domains[0].hip_path(3) = std::nan("");
  EXPECT_THROW(ValidateGaitReference(nan_path), std::invalid_argument);
}

TEST(OutputTracker, SetReferenceOfTheSameSizesDoesNotAllocate) {
  OutputTracker tracker(HipPathReference(0.5), kNv, kNu, 0.1);
  GaitReference next = HipPathReference(0.7);
  next.domains[1].alpha.setConstant(0.25);
  next.domains[0].hip_path.reverseInPlace();
  const long before = HeapAllocations();
  tracker.SetReference(next);
  EXPECT_EQ(HeapAllocations() - before, 0);
  EXPECT_EQ(tracker.reference().domains[1].alpha, next.domains[1].alpha);
  EXPECT_EQ(tracker.reference().domains[0].hip_path, next.domains[0].hip_path);
  EXPECT_EQ(tracker.reference().domains[0].duration, 0.7);

  // The new curves are the ones evaluated: hip held at the reversed path's end past τ = 1.
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kDoubleSupport);
  const Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  const ConstrainedDynamicsResult dynamics = StillDynamics();
  const OutputDynamics& out =
      tracker.Update(Domain::kDoubleSupport, true, 2.0, 0.0, actual, qvel, dynamics);
  EXPECT_NEAR(out.eta(0), -next.hip_position_gain * next.domains[0].hip_path(7), 1e-12);

  // A bad one is refused and the current one kept.
  GaitReference bad = next;
  bad.domains[0].alpha(2, 3) = std::nan("");
  EXPECT_THROW(tracker.SetReference(bad), std::invalid_argument);
  EXPECT_EQ(tracker.reference().domains[0].alpha, next.domains[0].alpha);
}

TEST(OutputTracker, AMonotonePhaseHoldsWhereTheHipWasFurthest) {
  const double hip_start = -0.2, span = 0.3, hip_rate = 0.6;  // τ̇ = 2 /s when moving
  GaitReference reference = HipPhaseReference(hip_start, span);
  reference.monotone_phase = true;
  const DomainReference& single = reference.domains[static_cast<size_t>(Domain::kSingleSupport)];
  OutputTracker tracker(reference, kNv, kNu, 0.1);
  ActualOutputs actual(kNv);
  actual.count = OutputCount(Domain::kSingleSupport);
  actual.hip_jacobian(0) = 1.0;
  Eigen::VectorXd qvel = Eigen::VectorXd::Zero(kNv);
  const ConstrainedDynamicsResult dynamics = StillDynamics();
  const int n2 = actual.count;
  const Bezier curves(single.alpha);
  const auto at = [&](double tau, double rate, bool entering = false) -> const OutputDynamics& {
    actual.hip_position = hip_start + tau * span;
    qvel(0) = rate;
    // Past the entry blend (0.1 s), so the outputs are the curves' alone.
    return tracker.Update(Domain::kSingleSupport, entering, entering ? 0.0 : 1.0, 0.0, actual, qvel,
                          dynamics);
  };
  at(0.2, hip_rate, true);
  EXPECT_NEAR(at(0.6, hip_rate).tau, 0.6, 1e-12);
  // The hip falls back to τ = 0.4 (moving backwards): the outputs stay at b(0.6), at rest,
  // and the phase drops out of the effective Jacobian (the output rows' gain is the actual
  // outputs' alone, here zero).
  const OutputDynamics& back = at(0.4, -hip_rate);
  EXPECT_NEAR(back.tau, 0.6, 1e-12);
  const BezierValue furthest = curves.Evaluate(0.6);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(back.desired(i), furthest.value(i), 1e-12) << i;
    EXPECT_NEAR(back.eta(1 + n2 + i), 0.0, 1e-12) << i;
  }
  // Past the furthest point again it moves on at b′(τ)·τ̇.
  const OutputDynamics& ahead = at(0.7, hip_rate);
  EXPECT_NEAR(ahead.tau, 0.7, 1e-12);
  const BezierValue now = curves.Evaluate(0.7);
  for (int i = 0; i < n2; ++i) {
    EXPECT_NEAR(ahead.eta(1 + n2 + i), -now.first(i) * hip_rate / span, 1e-9) << i;
  }
  // A new domain starts afresh; without the setting τ follows the hip back.
  EXPECT_NEAR(at(0.3, hip_rate, true).tau, 0.3, 1e-12);
  reference.monotone_phase = false;
  tracker.SetReference(reference);
  at(0.2, hip_rate, true);
  at(0.6, hip_rate);
  EXPECT_NEAR(at(0.4, -hip_rate).tau, 0.4, 1e-12);
}

}  // namespace
}  // namespace stonewalk
