// GaitProblem's constraint blocks (gait_problem.h lists them), added in the order of
// their rows: per domain, each node's dynamics, outputs and contact rows, then the
// domain's Hermite–Simpson defects and phase rows; then the domain transitions.
#include <string>
#include <vector>

#include "control/bezier.h"
#include "gait/collocation.h"
#include "gait/gait_problem.h"
#include "gait/gait_problem_internal.h"
#include "gait/impact.h"

namespace stonewalk::gait {
namespace internal {

// The constraints that λ holds, stacked: the left (stance) sole's pose, then in double
// support the right sole's, or in single support the swing (right) foot's spring with
// q̈ = 0 at every node (it keeps the rate it had at lift-off; the shipped gait's closes
// 5 mm over the swing, within the spring's range). Unloaded, the
// real sole hangs on the spring's stop (its range starts at zero compression); the gait
// model has no joint limits, and without this row gravity pulled the sole below the stop,
// which the bounds forbid only at the nodes: the optimiser then zig-zagged the swing
// leg's accelerations from node to node to stay inside them.
void ContactKinematics(const RobotState& s, int contacts, int swing_spring_dof,
                       Eigen::MatrixXd* jacobian, Vec* jdot_qdot) {
  jacobian->setZero(contacts, s.qvel.size());
  jdot_qdot->setZero(contacts);
  jacobian->topRows<6>() = s.left_sole.jacobian;
  jdot_qdot->head<6>() = s.left_sole.jdot_qdot;
  if (contacts == 12) {
    jacobian->bottomRows<6>() = s.right_sole.jacobian;
    jdot_qdot->tail<6>() = s.right_sole.jdot_qdot;
  } else {
    (*jacobian)(6, swing_spring_dof) = 1.0;
  }
}

}  // namespace internal

namespace {

using internal::CMap;
using internal::ContactKinematics;
using internal::kInf;
using internal::kWrench;
using internal::Vec;

constexpr double kMinPhaseSpan = 0.02;  // δp_hip must advance this much per domain [m]
constexpr Foot kStance = Foot::kLeft;   // the gait is designed for a left stance foot

std::vector<int> Range(int first, int count) {
  std::vector<int> out(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) out[static_cast<size_t>(i)] = first + i;
  return out;
}

std::vector<int> Join(std::initializer_list<std::vector<int>> parts) {
  std::vector<int> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

// Pose error of a sole that must rest flat and unyawed with its centre at `place`:
// position error, then the small-angle rotation vector vee(R − Rᵀ)/2 (world axes).
void SolePoseError(const SoleKinematics& sole, const Eigen::Vector3d& place, double* out) {
  const Eigen::Matrix3d& r = sole.rotation;
  const Eigen::Vector3d position = sole.position - place;
  for (int i = 0; i < 3; ++i) out[i] = position[i];
  out[3] = 0.5 * (r(2, 1) - r(1, 2));
  out[4] = 0.5 * (r(0, 2) - r(2, 0));
  out[5] = 0.5 * (r(1, 0) - r(0, 1));
}

}  // namespace

void GaitProblem::BuildBlocks() {
  for (const DomainLayout& d : domains_) {
    for (int k = 0; k < d.nodes; ++k) {
      const std::string where =
          std::string(ToString(d.domain)) + " node " + std::to_string(k) + " ";
      AddNodeDynamics(d, k, where);
      AddNodeOutputs(d, k, where);
      AddNodeContact(d, k, where);
    }
    AddIntervalDefects(d);
    AddPhaseNormalisation(d);
  }
  AddDomainContinuity();
  AddTouchdown();
  AddImpact();
  AddRelabelling();
}

void GaitProblem::AddNodeDynamics(const DomainLayout& d, int k, const std::string& where) {
  const double step_length = config_.target.step_length, step_width = config_.target.step_width;
  const JointMap map = map_;
  const int nv = model_->nv, nu = model_->nu;
  const int swing_spring_dof = map_.dof[kRightSpring];
  const int nc = d.contacts;
  const int node = d.Node(k);
  // Dynamics and the holonomic constraints (§II-B). The soles in contact are held at
  // their places at the position level at every node but the domain's first, whose
  // position and velocity are fixed by the previous domain (continuity, or the impact
  // and relabelling); there the acceleration level J q̈ + J̇q̇ = 0 fixes q̈ instead.
  // Acceleration rows alone at every node let the soles drift within the collocation
  // error, and the optimiser used it (the stance sole slid up to 5 cm and turned
  // 0.04 rad in a step); both levels at every node would be redundant rows.
  const bool hold_position = k > 0;
  const Eigen::Vector3d trailing_place(-step_length, -step_width, 0.0);
  AddBlock(where + "dynamics", Range(node, d.node_size), nv + nc, Vec::Zero(nv + nc),
           Vec::Zero(nv + nc), [=](const double* x, double* out, RobotEvaluator& robot) {
             const RobotState& s = robot.Evaluate(x + DomainLayout::kQ, x + DomainLayout::kQdot);
             const Vec qacc = ToQacc(map, CMap(x + DomainLayout::kQ), CMap(x + DomainLayout::kQdot),
                                     CMap(x + DomainLayout::kQddot));
             Eigen::MatrixXd jc;
             Vec jdq;
             ContactKinematics(s, nc, swing_spring_dof, &jc, &jdq);
             const Eigen::Map<const Vec> u(x + DomainLayout::kTorque, nu),
                 f(x + DomainLayout::kForce, nc);
             Eigen::Map<Vec>(out, nv) =
                 s.dynamics.M * qacc + s.dynamics.bias - s.dynamics.B * u - jc.transpose() * f;
             if (!hold_position) {
               Eigen::Map<Vec>(out + nv, nc) = jc * qacc + jdq;
               return;
             }
             SolePoseError(s.left_sole, Eigen::Vector3d::Zero(), out + nv);
             if (nc == 2 * kWrench) {
               SolePoseError(s.right_sole, trailing_place, out + nv + kWrench);
             } else {
               // At rest on its stop: see ContactKinematics.
               out[nv + kWrench] = qacc[swing_spring_dof];
             }
           });
}

void GaitProblem::AddNodeOutputs(const DomainLayout& d, int k, const std::string& where) {
  // Virtual constraints y2^a(q) = b(τ(q), α), with ẏ2 = 0 at the domain's first node (the
  // orbit on the zero dynamics), the hip velocity band, and the swing clearance.
  const auto& b = config_.bounds;
  const double vd = config_.target.speed;
  const LegGeometry leg = leg_;
  const int node = d.Node(k);
  const bool first = k == 0;
  const bool skip_swing_foot = d.domain == Domain::kSingleSupport && first;
  const int positions = skip_swing_foot ? kFirstSwingFootOutput : d.outputs;
  const int velocities = first ? positions : 0;
  const bool clearance = d.domain == Domain::kSingleSupport && k > 0 && k + 1 < d.nodes;
  const int rows = positions + velocities + 1 + (clearance ? 1 : 0);
  Vec lo = Vec::Zero(rows), hi = Vec::Zero(rows);
  lo[positions + velocities] = -b.hip_velocity_band;
  hi[positions + velocities] = b.hip_velocity_band;
  if (clearance) {
    const double sigma = static_cast<double>(k) / (d.nodes - 1);
    const double profile = 4.0 * sigma * (1.0 - sigma);
    lo[rows - 1] = b.swing_clearance * profile * profile;
    hi[rows - 1] = kInf;
  }
  const int outputs = d.outputs;
  const Domain domain = d.domain;
  const int q_count = 2 * kCoordinates, alpha_count = outputs * kBezierCoefficients;
  AddBlock(where + "outputs",
           Join({Range(node, q_count), Range(d.alpha, alpha_count), Range(d.phase, 2)}), rows, lo,
           hi, [=](const double* x, double* out, RobotEvaluator& robot) {
             const CMap q(x), qdot(x + kCoordinates);
             // Double-support outputs are linear in q and need no model evaluation.
             static const RobotState kUnused;
             const RobotState& s =
                 domain == Domain::kSingleSupport ? robot.Evaluate(x, x + kCoordinates) : kUnused;
             Vec y, ydot;
             ActualOutputs(domain, kStance, leg, q, qdot, s, &y, &ydot);
             using RowMajor =
                 Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
             const Eigen::Map<const RowMajor> alpha(x + q_count, outputs, kBezierCoefficients);
             const double p0 = x[q_count + alpha_count], p1 = x[q_count + alpha_count + 1];
             const double span = p1 - p0;
             const double tau = (HipPosition(leg, kStance, q) - p0) / span;
             const double tau_rate = HipVelocity(leg, kStance, qdot) / span;
             const Bezier bezier(alpha);
             Vec value(outputs), first_derivative(outputs), second(outputs);
             bezier.Evaluate(tau, value, first_derivative, second);
             int r = 0;
             for (int i = 0; i < positions; ++i) out[r++] = y[i] - value[i];
             for (int i = 0; i < velocities; ++i) {
               out[r++] = ydot[i] - first_derivative[i] * tau_rate;
             }
             out[r++] = HipVelocity(leg, kStance, qdot) - vd;
             if (clearance) out[r++] = s.right_sole.position.z();
           });
}

void GaitProblem::AddNodeContact(const DomainLayout& d, int k, const std::string& where) {
  // Contact wrench admissibility, linear in λ (world axes = sole axes: feet flat, unyawed):
  // normal force, friction pyramid, centre of pressure, yaw moment; at lift-off the
  // trailing sole's wrench is zero (the ds guard).
  const auto& b = config_.bounds;
  const LegGeometry& leg = leg_;
  const int nc = d.contacts;
  const int node = d.Node(k);
  const bool lift_off = d.domain == Domain::kDoubleSupport && k + 1 == d.nodes;
  const int feet = nc / kWrench;
  const int contact_rows = lift_off ? 11 + kWrench : 11 * feet;
  Vec clo = Vec::Constant(contact_rows, -kInf), chi = Vec::Zero(contact_rows);
  for (int foot = 0; foot < feet; ++foot) {
    const bool trailing = foot == 1;
    if (lift_off && trailing) {
      clo.segment(11, kWrench).setZero();
      continue;
    }
    clo[11 * foot] = d.domain == Domain::kSingleSupport || !trailing ? b.min_normal_force : 0.0;
    chi[11 * foot] = b.max_normal_force;
  }
  const double mu = b.friction, cx = b.cop_margin * leg.foot_half_length,
               cy = b.cop_margin * leg.foot_half_width, cz = b.yaw_moment;
  AddBlock(where + "contact", Range(node + DomainLayout::kForce, nc), contact_rows, clo, chi,
           [=](const double* f, double* out, RobotEvaluator&) {
             for (int foot = 0; foot < feet; ++foot) {
               const double* w = f + kWrench * foot;
               double* o = out + 11 * foot;
               if (lift_off && foot == 1) {
                 for (int i = 0; i < kWrench; ++i) o[i] = w[i];
                 continue;
               }
               const double fz = w[2];
               o[0] = fz;
               o[1] = w[0] - mu * fz;
               o[2] = -w[0] - mu * fz;
               o[3] = w[1] - mu * fz;
               o[4] = -w[1] - mu * fz;
               o[5] = w[4] - cx * fz;  // CoP x = −m_y / f_z
               o[6] = -w[4] - cx * fz;
               o[7] = w[3] - cy * fz;  // CoP y = m_x / f_z
               o[8] = -w[3] - cy * fz;
               o[9] = w[5] - cz * fz;
               o[10] = -w[5] - cz * fz;
             }
           });
}

void GaitProblem::AddIntervalDefects(const DomainLayout& d) {
  // Hermite–Simpson defects of each interval over the states (q, q̇, q̈) of its three nodes.
  const double h = d.interval();
  const int state_count = 3 * kCoordinates;
  for (int i = 0; i < d.intervals; ++i) {
    const int rows = 4 * kCoordinates;
    AddBlock(std::string(ToString(d.domain)) + " interval " + std::to_string(i) + " defects",
             Join({Range(d.Node(2 * i), state_count), Range(d.Node(2 * i + 1), state_count),
                   Range(d.Node(2 * i + 2), state_count)}),
             rows, Vec::Zero(rows), Vec::Zero(rows),
             [=](const double* x, double* out, RobotEvaluator&) {
               using M = Eigen::Map<const Vec>;
               const int n = kCoordinates;
               const double* s0 = x;
               const double* sm = x + state_count;
               const double* s1 = x + 2 * state_count;
               HermiteSimpsonDefects(h, M(s0, n), M(s0 + n, n), M(s0 + 2 * n, n), M(sm, n),
                                     M(sm + n, n), M(sm + 2 * n, n), M(s1, n), M(s1 + n, n),
                                     M(s1 + 2 * n, n), Eigen::Map<Vec>(out, 4 * n));
             });
  }
}

void GaitProblem::AddPhaseNormalisation(const DomainLayout& d) {
  // δp_hip at the domain's boundaries (the phase variable's normalisation), advancing by
  // at least kMinPhaseSpan so that τ is well defined.
  const LegGeometry leg = leg_;
  Vec lo = Vec::Zero(3), hi = Vec::Zero(3);
  lo[2] = kMinPhaseSpan;
  hi[2] = kInf;
  AddBlock(std::string(ToString(d.domain)) + " phase",
           Join({Range(d.phase, 2), Range(d.Node(0), kCoordinates),
                 Range(d.Node(d.nodes - 1), kCoordinates)}),
           3, lo, hi, [=](const double* x, double* out, RobotEvaluator&) {
             out[0] = x[0] - HipPosition(leg, kStance, CMap(x + 2));
             out[1] = x[1] - HipPosition(leg, kStance, CMap(x + 2 + kCoordinates));
             out[2] = x[1] - x[0];
           });
}

void GaitProblem::AddDomainContinuity() {
  // ds → ss: identity reset (the guard, the trailing wrench at zero, is a contact row).
  const DomainLayout& ds = domains_[0];
  const DomainLayout& ss = domains_[1];
  const int state = 2 * kCoordinates;
  AddBlock("ds->ss continuity",
           Join({Range(ds.Node(ds.nodes - 1), state), Range(ss.Node(0), state)}), state,
           Vec::Zero(state), Vec::Zero(state), [=](const double* x, double* out, RobotEvaluator&) {
             for (int i = 0; i < state; ++i) out[i] = x[state + i] - x[i];
           });
}

void GaitProblem::AddTouchdown() {
  // ss guard and step targets: the swing sole lands (L, −W, 0) from the stance sole,
  // measured sole to sole, gently. The stance sole is held at the origin, so this is
  // also the world position that the relabelling's fixed shift by (L, W) assumes.
  const auto& b = config_.bounds;
  const double step_length = config_.target.step_length, step_width = config_.target.step_width;
  const DomainLayout& ss = domains_[1];
  const int state = 2 * kCoordinates;
  const int last = ss.Node(ss.nodes - 1);
  Vec lo(6), hi(6);
  lo << 0, 0, 0, -b.impact_velocity_tangential, -b.impact_velocity_tangential,
      -b.impact_velocity_down;
  hi << 0, 0, 0, b.impact_velocity_tangential, b.impact_velocity_tangential, 0.0;
  AddBlock("touchdown", Range(last, state), 6, lo, hi,
           [=](const double* x, double* out, RobotEvaluator& robot) {
             const RobotState& s = robot.Evaluate(x, x + kCoordinates);
             const Eigen::Vector3d position = s.right_sole.position - s.left_sole.position -
                                              Eigen::Vector3d(step_length, -step_width, 0.0);
             const Eigen::Vector3d velocity = s.right_sole.jacobian.topRows<3>() * s.qvel;
             for (int i = 0; i < 3; ++i) out[i] = position[i], out[3 + i] = velocity[i];
           });
}

void GaitProblem::AddImpact() {
  // Plastic impact with both soles in contact afterwards: M(q̇⁺ − q̇⁻) = JᵀΛ and J q̇⁺ = 0.
  const JointMap map = map_;
  const int nv = model_->nv;
  const int swing_spring_dof = map_.dof[kRightSpring];
  const DomainLayout& ss = domains_[1];
  const int state = 2 * kCoordinates;
  const int last = ss.Node(ss.nodes - 1);
  const int rows = nv + 2 * kWrench;
  AddBlock("impact",
           Join({Range(last, state), Range(impact_velocity_, kCoordinates),
                 Range(impact_impulse_, 2 * kWrench)}),
           rows, Vec::Zero(rows), Vec::Zero(rows),
           [=](const double* x, double* out, RobotEvaluator& robot) {
             const RobotState& s = robot.Evaluate(x, x + kCoordinates);
             const Vec plus = ToQvel(map, CMap(x), CMap(x + state));
             const Eigen::Map<const Vec> impulse(x + state + kCoordinates, 2 * kWrench);
             Eigen::MatrixXd j;
             Vec unused;
             ContactKinematics(s, 2 * kWrench, swing_spring_dof, &j, &unused);
             Eigen::Map<Vec>(out, nv) = s.dynamics.M * (plus - s.qvel) - j.transpose() * impulse;
             Eigen::Map<Vec>(out + nv, 2 * kWrench) = j * plus;
           });
}

void GaitProblem::AddRelabelling() {
  // Relabelling closes the orbit: the first ds node is the mirrored post-impact state.
  const double step_length = config_.target.step_length, step_width = config_.target.step_width;
  const JointMap map = map_;
  const DomainLayout& ds = domains_[0];
  const DomainLayout& ss = domains_[1];
  const int state = 2 * kCoordinates;
  const int last = ss.Node(ss.nodes - 1);
  AddBlock("relabelling",
           Join({Range(ds.Node(0), state), Range(last, kCoordinates),
                 Range(impact_velocity_, kCoordinates)}),
           state, Vec::Zero(state), Vec::Zero(state),
           [=](const double* x, double* out, RobotEvaluator&) {
             const CMap q_minus(x + state), plus(x + state + kCoordinates);
             const Coordinates q = RelabelPosition(map, q_minus, step_length, step_width);
             const Coordinates rate = RelabelRate(map, q_minus, plus);
             for (int i = 0; i < kCoordinates; ++i) {
               out[i] = x[i] - q[i];
               out[kCoordinates + i] = x[kCoordinates + i] - rate[i];
             }
           });
}

}  // namespace stonewalk::gait
