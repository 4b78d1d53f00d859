#include "gait/gait_problem.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>

#include "control/bezier.h"
#include "gait/collocation.h"
#include "gait/impact.h"
#include "gait/initial_guess.h"

namespace stonewalk::gait {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kWrench = 6;
constexpr int kSpringStop = 1;  // λ row of the swing spring's stop in single support
constexpr double kSpringStopAllowance = 1e-3;  // [m] below the spring's range, see below
constexpr double kMinPhaseSpan = 0.02;  // δp_hip must advance this much per domain [m]

using Vec = Eigen::VectorXd;
using CMap = Eigen::Map<const Coordinates>;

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

// The constraints that λ holds, stacked: the left (stance) sole's pose, then in double
// support the right sole's, or in single support the swing (right) foot's spring with
// q̈ = 0 at every node (it keeps the rate it had at lift-off; the shipped gait's closes
// 5 mm over the swing, within the spring's range). Unloaded, the
// real sole hangs on the spring's stop (its range starts at zero compression); the gait
// model has no joint limits, and without this row gravity pulled the sole below the stop,
// which the bounds forbid only at the nodes: the optimiser then zig-zagged the swing
// leg's accelerations from node to node to stay inside them.
void ContactKinematics(const RobotState& s, int contacts, int swing_spring_dof, Eigen::MatrixXd* jacobian,
                       Vec* jdot_qdot) {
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

std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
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

struct GaitProblem::Block {
  std::string name;
  std::vector<int> variables;
  int row = 0;
  int rows = 0;
  std::function<void(const double*, double*, RobotEvaluator&)> eval;
  std::vector<std::vector<int>> pattern;  // per local variable: rows with nonzeros
  int first_nonzero = 0;
};

GaitProblem::GaitProblem(const mjModel* model, const GaitConfig& config, const Vec* start)
    : model_(model), config_(config), map_(MakeJointMap(model)), leg_(ReadLegGeometry(model)) {
  mass_ = mj_getTotalmass(model);
  for (int t = 0; t < std::max(1, config.solver.threads); ++t) {
    workers_.push_back(std::make_unique<RobotEvaluator>(model));
  }
  const double step_time = config.target.step_length / config.target.speed;
  AddDomainVariables(Domain::kDoubleSupport, config.domains.ds_intervals, config.domains.ds_duration);
  AddDomainVariables(Domain::kSingleSupport, config.domains.ss_intervals,
                     step_time - config.domains.ds_duration);
  auto add = [&](int count, double lo, double hi, double scale) {
    const int first = static_cast<int>(lower_list_.size());
    for (int i = 0; i < count; ++i) {
      lower_list_.push_back(lo);
      upper_list_.push_back(hi);
      scale_list_.push_back(scale);
    }
    return first;
  };
  for (auto& d : domains_) {
    d.alpha = add(d.outputs * kBezierCoefficients, -3.0, 3.0, 1.0);
    d.phase = add(2, -2.0, 2.0, 0.1);
  }
  // The swing sole's roll, pitch and yaw outputs have desired value 0 (docs/method.md §2).
  const DomainLayout& ss = domains_[1];
  for (int i = kFirstSwingFootOutput; i < ss.outputs; ++i) {
    for (int k = 0; k < kBezierCoefficients; ++k) {
      lower_list_[static_cast<size_t>(ss.alpha + i * kBezierCoefficients + k)] = 0.0;
      upper_list_[static_cast<size_t>(ss.alpha + i * kBezierCoefficients + k)] = 0.0;
    }
  }
  impact_velocity_ = add(kCoordinates, -20.0, 20.0, 1.0);
  impact_impulse_ = add(2 * kWrench, -2000.0, 2000.0, 10.0);
  lower_ = Eigen::Map<Vec>(lower_list_.data(), static_cast<Eigen::Index>(lower_list_.size()));
  upper_ = Eigen::Map<Vec>(upper_list_.data(), static_cast<Eigen::Index>(upper_list_.size()));
  scale_ = Eigen::Map<Vec>(scale_list_.data(), static_cast<Eigen::Index>(scale_list_.size()));
  BuildBlocks();
  g_lower_ = Eigen::Map<Vec>(g_lower_list_.data(), num_rows_);
  g_upper_ = Eigen::Map<Vec>(g_upper_list_.data(), num_rows_);
  if (start) {
    SetInitialGuess(*start);
  } else {
    BuildGuess();
  }
  FindSparsity();
}

GaitProblem::~GaitProblem() = default;

void GaitProblem::AddDomainVariables(Domain domain, int intervals, double duration) {
  DomainLayout d;
  d.domain = domain;
  d.intervals = intervals;
  d.nodes = 2 * intervals + 1;
  d.duration = duration;
  d.contacts = domain == Domain::kDoubleSupport ? 2 * kWrench : kWrench + kSpringStop;
  d.outputs = OutputCount(domain);
  d.node_size = DomainLayout::kForce + d.contacts;
  d.first_variable = static_cast<int>(lower_list_.size());
  const BoundSettings& b = config_.bounds;
  const double torso = b.torso_angle;
  const double step_length = config_.target.step_length, step_width = config_.target.step_width;
  const double t0 = domain == Domain::kSingleSupport ? config_.domains.ds_duration : 0.0;
  auto is_waist = [](int i) { return i >= CoordinateOf(kWaistYaw) && i <= CoordinateOf(kWaistPitch); };
  auto is_spring = [](int i) { return i == CoordinateOf(kLeftSpring) || i == CoordinateOf(kRightSpring); };
  for (int k = 0; k < d.nodes; ++k) {
    // The pelvis advances with the pattern of the initial guess (gait/initial_guess.h):
    // between the soles in ds, over the stance sole in mid-ss, half a step behind the
    // new stance sole at impact.
    const double pelvis_x = -0.5 * step_length + config_.target.speed * (t0 + 0.5 * k * d.interval());
    for (int i = 0; i < kCoordinates; ++i) {
      double lo = -kInf, hi = kInf;
      if (i == 0) lo = pelvis_x - b.pelvis_forward_band, hi = pelvis_x + b.pelvis_forward_band;
      if (i == 1) lo = -0.5 * step_width - b.pelvis_lateral_band, hi = -0.5 * step_width + b.pelvis_lateral_band;
      if (i == 2) lo = 0.5, hi = 1.3;
      if (i >= kBaseRoll && i <= kBaseYaw) lo = -torso, hi = torso;
      if (i == kBaseYaw) lo = std::max(lo, -b.pelvis_yaw), hi = std::min(hi, b.pelvis_yaw);
      if (i >= kFirstJoint) {
        const int joint = mj_name2id(model_, mjOBJ_JOINT, kJointNames[i - kFirstJoint]);
        lo = model_->jnt_range[2 * joint];
        hi = model_->jnt_range[2 * joint + 1];
        // An unloaded sole stretches its spring by m g / k (0.3 mm) past the stop that the
        // gait model lacks (ContactKinematics).
        if (is_spring(i)) lo -= kSpringStopAllowance;
        // At lift-off the trailing sole carries no load, so its spring is back at rest
        // (a compressed spring would push the unloaded sole into the ground).
        if (i == CoordinateOf(kRightSpring) && domain == Domain::kDoubleSupport && k + 1 == d.nodes) hi = 0.0;
        if (is_waist(i)) lo = std::max(lo, -b.waist_angle), hi = std::min(hi, b.waist_angle);
      }
      lower_list_.push_back(lo);
      upper_list_.push_back(hi);
      scale_list_.push_back(1.0);
    }
    for (int i = 0; i < kCoordinates; ++i) {
      double rate = i >= kFirstJoint && !is_spring(i) ? b.joint_rate : 20.0;
      if (i == 2) rate = b.pelvis_vertical_rate;
      lower_list_.push_back(-rate);
      upper_list_.push_back(rate);
      scale_list_.push_back(1.0);
    }
    for (int i = 0; i < kCoordinates; ++i) {
      lower_list_.push_back(-1000.0);
      upper_list_.push_back(1000.0);
      scale_list_.push_back(10.0);
    }
    for (int i = 0; i < model_->nu; ++i) {
      lower_list_.push_back(-config_.bounds.torque);
      upper_list_.push_back(config_.bounds.torque);
      scale_list_.push_back(50.0);
    }
    for (int i = 0; i < d.contacts; ++i) {
      const bool force = i % kWrench < 3;
      lower_list_.push_back(-5000.0);
      upper_list_.push_back(5000.0);
      scale_list_.push_back(force ? 300.0 : 30.0);
    }
  }
  domains_.push_back(d);
}

void GaitProblem::AddBlock(std::string name, std::vector<int> variables, int rows, Vec lower, Vec upper,
                           std::function<void(const double*, double*, RobotEvaluator&)> eval) {
  auto block = std::make_unique<Block>();
  block->name = std::move(name);
  block->variables = std::move(variables);
  block->row = num_rows_;
  block->rows = rows;
  block->eval = std::move(eval);
  num_rows_ += rows;
  for (int r = 0; r < rows; ++r) {
    g_lower_list_.push_back(lower[r]);
    g_upper_list_.push_back(upper[r]);
  }
  blocks_.push_back(std::move(block));
}

void GaitProblem::BuildBlocks() {
  const auto& b = config_.bounds;
  const double vd = config_.target.speed;
  const double step_length = config_.target.step_length, step_width = config_.target.step_width;
  const LegGeometry leg = leg_;
  const JointMap map = map_;
  const int nv = model_->nv, nu = model_->nu;
  const Foot stance = Foot::kLeft;
  const int swing_spring_dof = map_.dof[kRightSpring];

  for (const DomainLayout& d : domains_) {
    const int nc = d.contacts;
    for (int k = 0; k < d.nodes; ++k) {
      const int node = d.Node(k);
      const std::string where = std::string(ToString(d.domain)) + " node " + std::to_string(k) + " ";
      // Dynamics and the holonomic constraints (§II-B). The soles in contact are held at
      // their places at the position level at every node but the domain's first, whose
      // position and velocity are fixed by the previous domain (continuity, or the impact
      // and relabelling); there the acceleration level J q̈ + J̇q̇ = 0 fixes q̈ instead.
      // Acceleration rows alone at every node let the soles drift within the collocation
      // error, and the optimiser used it (the stance sole slid up to 5 cm and turned
      // 0.04 rad in a step); both levels at every node would be redundant rows.
      const bool hold_position = k > 0;
      const Eigen::Vector3d trailing_place(-step_length, -step_width, 0.0);
      AddBlock(where + "dynamics", Range(node, d.node_size), nv + nc, Vec::Zero(nv + nc), Vec::Zero(nv + nc),
               [=](const double* x, double* out, RobotEvaluator& robot) {
                 const RobotState& s = robot.Evaluate(x + DomainLayout::kQ, x + DomainLayout::kQdot);
                 const Vec qacc = ToQacc(map, CMap(x + DomainLayout::kQ), CMap(x + DomainLayout::kQdot),
                                         CMap(x + DomainLayout::kQddot));
                 Eigen::MatrixXd jc;
                 Vec jdq;
                 ContactKinematics(s, nc, swing_spring_dof, &jc, &jdq);
                 const Eigen::Map<const Vec> u(x + DomainLayout::kTorque, nu), f(x + DomainLayout::kForce, nc);
                 Eigen::Map<Vec>(out, nv) = s.dynamics.M * qacc + s.dynamics.bias - s.dynamics.B * u -
                                            jc.transpose() * f;
                 if (!hold_position) {
                   Eigen::Map<Vec>(out + nv, nc) = jc * qacc + jdq;
                   return;
                 }
                 SolePoseError(s.left_sole, Eigen::Vector3d::Zero(), out + nv);
                 if (nc == 2 * kWrench) {
                   SolePoseError(s.right_sole, trailing_place, out + nv + kWrench);
                 } else {
                   out[nv + kWrench] = qacc[swing_spring_dof];  // at rest on its stop: see ContactKinematics
                 }
               });

      // Virtual constraints, hip velocity band, swing clearance.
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
      AddBlock(where + "outputs", Join({Range(node, q_count), Range(d.alpha, alpha_count), Range(d.phase, 2)}), rows,
               lo, hi,
               [=](const double* x, double* out, RobotEvaluator& robot) {
                 const CMap q(x), qdot(x + kCoordinates);
                 // Double-support outputs are linear in q and need no model evaluation.
                 static const RobotState kUnused;
                 const RobotState& s =
                     domain == Domain::kSingleSupport ? robot.Evaluate(x, x + kCoordinates) : kUnused;
                 Vec y, ydot;
                 ActualOutputs(domain, stance, leg, q, qdot, s, &y, &ydot);
                 const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
                     alpha(x + q_count, outputs, kBezierCoefficients);
                 const double p0 = x[q_count + alpha_count], p1 = x[q_count + alpha_count + 1];
                 const double span = p1 - p0;
                 const double tau = (HipPosition(leg, stance, q) - p0) / span;
                 const double tau_rate = HipVelocity(leg, stance, qdot) / span;
                 const Bezier bezier(alpha);
                 Vec value(outputs), first_derivative(outputs), second(outputs);
                 bezier.Evaluate(tau, value, first_derivative, second);
                 int r = 0;
                 for (int i = 0; i < positions; ++i) out[r++] = y[i] - value[i];
                 for (int i = 0; i < velocities; ++i) out[r++] = ydot[i] - first_derivative[i] * tau_rate;
                 out[r++] = HipVelocity(leg, stance, qdot) - vd;
                 if (clearance) out[r++] = s.right_sole.position.z();
               });

      // Contact wrench admissibility, linear in λ (world axes = sole axes: feet flat, unyawed).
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

    // Hermite–Simpson defects.
    const double h = d.interval();
    const int state_count = 3 * kCoordinates;
    for (int i = 0; i < d.intervals; ++i) {
      const int rows = 4 * kCoordinates;
      AddBlock(std::string(ToString(d.domain)) + " interval " + std::to_string(i) + " defects",
               Join({Range(d.Node(2 * i), state_count), Range(d.Node(2 * i + 1), state_count),
                     Range(d.Node(2 * i + 2), state_count)}),
               rows, Vec::Zero(rows), Vec::Zero(rows), [=](const double* x, double* out, RobotEvaluator&) {
                 using M = Eigen::Map<const Vec>;
                 const int n = kCoordinates;
                 const double* s0 = x;
                 const double* sm = x + state_count;
                 const double* s1 = x + 2 * state_count;
                 HermiteSimpsonDefects(h, M(s0, n), M(s0 + n, n), M(s0 + 2 * n, n), M(sm, n), M(sm + n, n),
                                       M(sm + 2 * n, n), M(s1, n), M(s1 + n, n), M(s1 + 2 * n, n),
                                       Eigen::Map<Vec>(out, 4 * n));
               });
    }

    // δp_hip at the domain's boundaries (the phase variable's normalisation).
    {
      Vec lo = Vec::Zero(3), hi = Vec::Zero(3);
      lo[2] = kMinPhaseSpan;
      hi[2] = kInf;
      AddBlock(std::string(ToString(d.domain)) + " phase",
               Join({Range(d.phase, 2), Range(d.Node(0), kCoordinates), Range(d.Node(d.nodes - 1), kCoordinates)}),
               3, lo, hi, [=](const double* x, double* out, RobotEvaluator&) {
                 out[0] = x[0] - HipPosition(leg, stance, CMap(x + 2));
                 out[1] = x[1] - HipPosition(leg, stance, CMap(x + 2 + kCoordinates));
                 out[2] = x[1] - x[0];
               });
    }
  }

  const DomainLayout& ds = domains_[0];
  const DomainLayout& ss = domains_[1];
  const int state = 2 * kCoordinates;
  // ds → ss: identity reset (the guard, the trailing wrench at zero, is a contact row).
  AddBlock("ds->ss continuity", Join({Range(ds.Node(ds.nodes - 1), state), Range(ss.Node(0), state)}), state, Vec::Zero(state),
           Vec::Zero(state), [=](const double* x, double* out, RobotEvaluator&) {
             for (int i = 0; i < state; ++i) out[i] = x[state + i] - x[i];
           });

  const int last = ss.Node(ss.nodes - 1);
  // ss guard and step targets: the swing sole lands (L, −W, 0) from the stance sole,
  // measured sole to sole, gently. The stance sole is held at the origin, so this is
  // also the world position that the relabelling's fixed shift by (L, W) assumes.
  {
    Vec lo(6), hi(6);
    lo << 0, 0, 0, -b.impact_velocity_tangential, -b.impact_velocity_tangential, -b.impact_velocity_down;
    hi << 0, 0, 0, b.impact_velocity_tangential, b.impact_velocity_tangential, 0.0;
    AddBlock("touchdown", Range(last, state), 6, lo, hi, [=](const double* x, double* out, RobotEvaluator& robot) {
      const RobotState& s = robot.Evaluate(x, x + kCoordinates);
      const Eigen::Vector3d position = s.right_sole.position - s.left_sole.position -
                                       Eigen::Vector3d(step_length, -step_width, 0.0);
      const Eigen::Vector3d velocity = s.right_sole.jacobian.topRows<3>() * s.qvel;
      for (int i = 0; i < 3; ++i) out[i] = position[i], out[3 + i] = velocity[i];
    });
  }
  // Plastic impact with both soles in contact afterwards.
  {
    const int rows = nv + 2 * kWrench;
    AddBlock("impact",
             Join({Range(last, state), Range(impact_velocity_, kCoordinates), Range(impact_impulse_, 2 * kWrench)}),
             rows, Vec::Zero(rows), Vec::Zero(rows), [=](const double* x, double* out, RobotEvaluator& robot) {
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
  // Relabelling closes the orbit: the first ds node is the mirrored post-impact state.
  AddBlock("relabelling", Join({Range(ds.Node(0), state), Range(last, kCoordinates), Range(impact_velocity_, kCoordinates)}),
           state, Vec::Zero(state), Vec::Zero(state), [=](const double* x, double* out, RobotEvaluator&) {
             const CMap q_minus(x + state), plus(x + state + kCoordinates);
             const Coordinates q = RelabelPosition(map, q_minus, step_length, step_width);
             const Coordinates rate = RelabelRate(map, q_minus, plus);
             for (int i = 0; i < kCoordinates; ++i) {
               out[i] = x[i] - q[i];
               out[kCoordinates + i] = x[kCoordinates + i] - rate[i];
             }
           });
}

NodeValues GaitProblem::Node(const Eigen::VectorXd& x, Domain domain, int k) const {
  const DomainLayout& d = layout(domain);
  const int node = d.Node(k);
  NodeValues v;
  v.q = x.segment<kCoordinates>(node + DomainLayout::kQ);
  v.qdot = x.segment<kCoordinates>(node + DomainLayout::kQdot);
  v.qddot = x.segment<kCoordinates>(node + DomainLayout::kQddot);
  v.torque = x.segment(node + DomainLayout::kTorque, model_->nu);
  v.force = x.segment(node + DomainLayout::kForce, d.contacts);
  return v;
}

void GaitProblem::SetInitialGuess(const Vec& x) {
  if (x.size() != num_variables()) {
    throw std::invalid_argument("warm start has " + std::to_string(x.size()) + " variables, the problem " +
                                std::to_string(num_variables()));
  }
  guess_ = x.cwiseMax(lower_).cwiseMin(upper_);
}

void GaitProblem::BuildGuess() {
  guess_ = Vec::Zero(num_variables());
  WalkingPattern pattern(model_, config_);
  RobotEvaluator& robot = *workers_[0];
  const int nu = model_->nu;
  double t0 = 0.0;
  for (const DomainLayout& d : domains_) {
    Eigen::MatrixXd outputs(d.nodes, d.outputs);
    Vec hip(d.nodes);
    for (int k = 0; k < d.nodes; ++k) {
      const double t = t0 + 0.5 * k * d.interval();
      const Coordinates q = pattern.Position(t), qdot = pattern.Rate(t), qddot = pattern.Acceleration(t);
      const int node = d.Node(k);
      guess_.segment<kCoordinates>(node + DomainLayout::kQ) = q;
      guess_.segment<kCoordinates>(node + DomainLayout::kQdot) = qdot;
      guess_.segment<kCoordinates>(node + DomainLayout::kQddot) = qddot;
      const RobotState& s = robot.Evaluate(q.data(), qdot.data());
      Eigen::MatrixXd jc;
      Vec jdq;
      ContactKinematics(s, d.contacts, map_.dof[kRightSpring], &jc, &jdq);
      // Torques and wrenches that best explain the pattern's accelerations (least norm).
      Eigen::MatrixXd actuation(model_->nv, nu + d.contacts);
      actuation << s.dynamics.B, jc.transpose();
      const Vec demand = s.dynamics.M * ToQacc(map_, q, qdot, qddot) + s.dynamics.bias;
      const Vec solution = actuation.completeOrthogonalDecomposition().solve(demand);
      guess_.segment(node + DomainLayout::kTorque, nu) =
          solution.head(nu).cwiseMax(-config_.bounds.torque).cwiseMin(config_.bounds.torque);
      guess_.segment(node + DomainLayout::kForce, d.contacts) = solution.tail(d.contacts);
      Vec y, ydot;
      ActualOutputs(d.domain, Foot::kLeft, leg_, q, qdot, s, &y, &ydot);
      outputs.row(k) = y.transpose();
      hip[k] = HipPosition(leg_, Foot::kLeft, q);
    }
    const double p0 = hip[0], p1 = hip[d.nodes - 1];
    guess_[d.phase] = p0;
    guess_[d.phase + 1] = p1;
    // Least-squares Bézier fit of the pattern's outputs over τ.
    const Bezier basis(Eigen::MatrixXd::Identity(kBezierCoefficients, kBezierCoefficients));
    Eigen::MatrixXd phi(d.nodes, kBezierCoefficients);
    for (int k = 0; k < d.nodes; ++k) phi.row(k) = basis.Evaluate((hip[k] - p0) / (p1 - p0)).value.transpose();
    const Eigen::MatrixXd alpha = phi.completeOrthogonalDecomposition().solve(outputs);  // 8 × outputs
    for (int i = 0; i < d.outputs; ++i) {
      for (int c = 0; c < kBezierCoefficients; ++c) {
        const int index = d.alpha + i * kBezierCoefficients + c;
        guess_[index] = std::clamp(alpha(c, i), lower_[index], upper_[index]);
      }
    }
    t0 += d.duration;
  }
  // Impact of the pattern's touchdown.
  const DomainLayout& ss = domains_[1];
  const NodeValues pre = Node(guess_, Domain::kSingleSupport, ss.nodes - 1);
  const RobotState& s = robot.Evaluate(pre.q.data(), pre.qdot.data());
  Eigen::MatrixXd j;
  Vec unused;
  ContactKinematics(s, 2 * kWrench, map_.dof[kRightSpring], &j, &unused);
  const ImpactResult impact = PlasticImpact(s.dynamics.M, j, s.qvel);
  guess_.segment<kCoordinates>(impact_velocity_) = FromQvel(map_, s.qpos, impact.qvel_plus);
  guess_.segment(impact_impulse_, 2 * kWrench) = impact.impulse;
  guess_ = guess_.cwiseMax(lower_).cwiseMin(upper_);
}

void GaitProblem::EvaluateBlock(const Block& block, const Eigen::VectorXd& x, double* out,
                                RobotEvaluator& robot) const {
  std::vector<double> local(block.variables.size());
  for (size_t i = 0; i < local.size(); ++i) local[i] = x[block.variables[i]];
  block.eval(local.data(), out, robot);
}

void GaitProblem::BlockJacobian(const Block& block, const Eigen::VectorXd& x, double* values,
                                RobotEvaluator& robot) const {
  const size_t n = block.variables.size();
  std::vector<double> local(n);
  for (size_t i = 0; i < n; ++i) local[i] = x[block.variables[i]];
  std::vector<double> plus(static_cast<size_t>(block.rows)), minus(static_cast<size_t>(block.rows));
  const bool central = config_.solver.central_differences;
  if (!central) block.eval(local.data(), minus.data(), robot);
  int nz = 0;
  for (size_t j = 0; j < n; ++j) {
    const auto& rows = block.pattern[j];
    if (rows.empty()) continue;
    const double step = config_.solver.fd_step * scale_[block.variables[j]];
    const double saved = local[j];
    local[j] = saved + step;
    block.eval(local.data(), plus.data(), robot);
    if (central) {
      local[j] = saved - step;
      block.eval(local.data(), minus.data(), robot);
    }
    local[j] = saved;
    const double width = central ? 2.0 * step : step;
    for (int r : rows) values[nz++] = (plus[static_cast<size_t>(r)] - minus[static_cast<size_t>(r)]) / width;
  }
}

void GaitProblem::ForEachBlock(const std::function<void(const Block&, RobotEvaluator&)>& work) {
  const size_t threads = workers_.size();
  auto run = [&](size_t t) {
    for (size_t i = t; i < blocks_.size(); i += threads) work(*blocks_[i], *workers_[t]);
  };
  if (threads == 1) {
    run(0);
    return;
  }
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& thread : pool) thread.join();
}

void GaitProblem::FindSparsity() {
  // Structural nonzeros: entries of the dense difference Jacobian that are nonzero at
  // the guess or at a random nearby point (a structural zero is exactly zero at both).
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vec probe = guess_;
  for (Eigen::Index i = 0; i < probe.size(); ++i) probe[i] += 0.05 * scale_[i] * unit(rng);
  for (auto& block : blocks_) {
    block->pattern.assign(block->variables.size(), {});
    for (auto& v : block->pattern) v.reserve(static_cast<size_t>(block->rows));
  }
  ForEachBlock([&](const Block& const_block, RobotEvaluator& robot) {
    Block& block = const_cast<Block&>(const_block);
    const size_t n = block.variables.size();
    const size_t rows = static_cast<size_t>(block.rows);
    std::vector<char> nonzero(n * rows, 0);
    for (const Vec* point : {&guess_, &probe}) {
      block.pattern.assign(n, {});
      for (auto& column : block.pattern) {
        column.resize(rows);
        for (size_t r = 0; r < rows; ++r) column[r] = static_cast<int>(r);
      }
      std::vector<double> values(n * rows);
      BlockJacobian(block, *point, values.data(), robot);
      for (size_t i = 0; i < values.size(); ++i) nonzero[i] |= values[i] != 0.0;
    }
    for (size_t j = 0; j < n; ++j) {
      block.pattern[j].clear();
      for (size_t r = 0; r < rows; ++r) {
        if (nonzero[j * rows + r]) block.pattern[j].push_back(static_cast<int>(r));
      }
    }
  });
  jac_rows_.clear();
  jac_cols_.clear();
  for (auto& block : blocks_) {
    block->first_nonzero = static_cast<int>(jac_rows_.size());
    for (size_t j = 0; j < block->variables.size(); ++j) {
      for (int r : block->pattern[j]) {
        jac_rows_.push_back(block->row + r);
        jac_cols_.push_back(block->variables[j]);
      }
    }
  }
}

Eigen::VectorXd GaitProblem::IntervalKink(const Eigen::VectorXd& x, const DomainLayout& d, int interval) {
  const auto a = [&](int k) { return x.segment<kCoordinates>(d.Node(k) + DomainLayout::kQddot); };
  Vec kink(kCoordinates);
  AccelerationKink(a(2 * interval), a(2 * interval + 1), a(2 * interval + 2), kink);
  return kink;
}

double GaitProblem::Objective(const Eigen::VectorXd& x) const {
  double total = 0.0;
  const double eps = config_.cost.power_smoothing;
  for (const DomainLayout& d : domains_) {
    for (int k = 0; k < d.nodes; ++k) {
      const double w = SimpsonWeight(k, d.intervals, d.interval());
      const int node = d.Node(k);
      for (int a = 0; a < model_->nu; ++a) {
        const double u = x[node + DomainLayout::kTorque + a];
        const double rate = x[node + DomainLayout::kQdot + CoordinateOf(kActuatedJoints[static_cast<size_t>(a)])];
        const double power = u * rate;
        total += w * (std::sqrt(power * power + eps * eps) - eps + config_.cost.torque_regularisation * u * u);
      }
    }
  }
  const double smoothing = config_.cost.acceleration_smoothing;
  if (smoothing > 0.0) {
    for (const DomainLayout& d : domains_) {
      for (int i = 0; i < d.intervals; ++i) {
        const Vec e = IntervalKink(x, d, i);
        total += smoothing * d.interval() * e.squaredNorm();
      }
    }
  }
  return total / (mass_ * 9.81 * config_.target.step_length);
}

Eigen::VectorXd GaitProblem::ObjectiveGradient(const Eigen::VectorXd& x) const {
  Vec grad = Vec::Zero(x.size());
  const double eps = config_.cost.power_smoothing;
  const double norm = 1.0 / (mass_ * 9.81 * config_.target.step_length);
  for (const DomainLayout& d : domains_) {
    for (int k = 0; k < d.nodes; ++k) {
      const double w = SimpsonWeight(k, d.intervals, d.interval()) * norm;
      const int node = d.Node(k);
      for (int a = 0; a < model_->nu; ++a) {
        const int iu = node + DomainLayout::kTorque + a;
        const int ir = node + DomainLayout::kQdot + CoordinateOf(kActuatedJoints[static_cast<size_t>(a)]);
        const double power = x[iu] * x[ir];
        const double dpower = power / std::sqrt(power * power + eps * eps);
        grad[iu] += w * (dpower * x[ir] + 2.0 * config_.cost.torque_regularisation * x[iu]);
        grad[ir] += w * dpower * x[iu];
      }
    }
  }
  const double smoothing = config_.cost.acceleration_smoothing;
  if (smoothing > 0.0) {
    for (const DomainLayout& d : domains_) {
      for (int i = 0; i < d.intervals; ++i) {
        const Vec e = IntervalKink(x, d, i);
        const double w = 2.0 * smoothing * d.interval() * norm;
        const int a0 = d.Node(2 * i) + DomainLayout::kQddot, am = d.Node(2 * i + 1) + DomainLayout::kQddot,
                  a1 = d.Node(2 * i + 2) + DomainLayout::kQddot;
        grad.segment<kCoordinates>(am) += w * e;
        grad.segment<kCoordinates>(a0) -= 0.5 * w * e;
        grad.segment<kCoordinates>(a1) -= 0.5 * w * e;
      }
    }
  }
  return grad;
}

void GaitProblem::Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  g->resize(num_rows_);
  ForEachBlock([&](const Block& block, RobotEvaluator& robot) {
    EvaluateBlock(block, x, g->data() + block.row, robot);
  });
}

void GaitProblem::Jacobian(const Eigen::VectorXd& x, Eigen::VectorXd* values) {
  values->resize(num_nonzeros());
  ForEachBlock([&](const Block& block, RobotEvaluator& robot) {
    BlockJacobian(block, x, values->data() + block.first_nonzero, robot);
  });
}

double GaitProblem::MaxViolation(const Eigen::VectorXd& x) {
  Vec g;
  Constraints(x, &g);
  double worst = 0.0;
  for (int i = 0; i < num_rows_; ++i) {
    worst = std::max({worst, g_lower_[i] - g[i], g[i] - g_upper_[i]});
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) worst = std::max({worst, lower_[i] - x[i], x[i] - upper_[i]});
  return worst;
}

std::string GaitProblem::VariableName(int index) const {
  for (const DomainLayout& d : domains_) {
    const int offset = index - d.first_variable;
    if (offset < 0 || offset >= d.nodes * d.node_size) continue;
    const int k = offset / d.node_size, i = offset % d.node_size;
    std::string name = std::string(ToString(d.domain)) + " node " + std::to_string(k) + " ";
    if (i < DomainLayout::kQdot) return name + "q[" + std::to_string(i) + "]";
    if (i < DomainLayout::kQddot)
      return name + "qdot[" + std::to_string(i - DomainLayout::kQdot) + "]";
    if (i < DomainLayout::kTorque)
      return name + "qddot[" + std::to_string(i - DomainLayout::kQddot) + "]";
    if (i < DomainLayout::kForce)
      return name + "torque[" + std::to_string(i - DomainLayout::kTorque) + "]";
    const int row = i - DomainLayout::kForce;
    if (d.domain == Domain::kSingleSupport && row == kWrench) return name + "swing spring stop force";
    return name + "wrench[" + std::to_string(row) + "]";
  }
  for (const DomainLayout& d : domains_) {
    if (index >= d.alpha && index < d.alpha + d.outputs * kBezierCoefficients) {
      return std::string(ToString(d.domain)) + " alpha[" + std::to_string(index - d.alpha) + "]";
    }
    if (index >= d.phase && index < d.phase + 2) {
      return std::string(ToString(d.domain)) + (index == d.phase ? " phase start" : " phase end");
    }
  }
  if (index >= impact_velocity_ && index < impact_velocity_ + kCoordinates) {
    return "impact qdot+[" + std::to_string(index - impact_velocity_) + "]";
  }
  return "impact impulse[" + std::to_string(index - impact_impulse_) + "]";
}

std::string GaitProblem::WorstConstraint(const Eigen::VectorXd& x) {
  Vec g;
  Constraints(x, &g);
  double worst = -1.0;
  std::string where;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double violation = std::max(lower_[i] - x[i], x[i] - upper_[i]);
    if (violation > worst) {
      worst = violation;
      where = "bound of " + VariableName(static_cast<int>(i)) + " (" + Scientific(violation) + ")";
    }
  }
  for (const auto& block : blocks_) {
    for (int r = 0; r < block->rows; ++r) {
      const int i = block->row + r;
      const double violation = std::max(g_lower_[i] - g[i], g[i] - g_upper_[i]);
      if (violation > worst) {
        worst = violation;
        where = block->name + " row " + std::to_string(r) + " (" + Scientific(violation) + ")";
      }
    }
  }
  return where;
}

}  // namespace stonewalk::gait
