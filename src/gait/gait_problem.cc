#include "gait/gait_problem.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <thread>

#include "control/bezier.h"
#include "gait/collocation.h"
#include "gait/gait_problem_internal.h"
#include "gait/impact.h"
#include "gait/initial_guess.h"

namespace stonewalk::gait {
namespace {

using internal::ContactKinematics;
using internal::kInf;
using internal::kWrench;
using internal::Vec;

constexpr int kSpringStop = 1;  // λ row of the swing spring's stop in single support
constexpr double kSpringStopAllowance = 1e-3;  // [m] below the spring's range, see below

std::string Scientific(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", value);
  return text;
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
  AddDomainVariables(Domain::kDoubleSupport, config.domains.ds_intervals,
                     config.domains.ds_duration);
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
  auto is_waist = [](int i) {
    return i >= CoordinateOf(kWaistYaw) && i <= CoordinateOf(kWaistPitch);
  };
  auto is_spring = [](int i) {
    return i == CoordinateOf(kLeftSpring) || i == CoordinateOf(kRightSpring);
  };
  for (int k = 0; k < d.nodes; ++k) {
    // The pelvis advances with the pattern of the initial guess (gait/initial_guess.h):
    // between the soles in ds, over the stance sole in mid-ss, half a step behind the
    // new stance sole at impact.
    const double pelvis_x =
        -0.5 * step_length + config_.target.speed * (t0 + 0.5 * k * d.interval());
    for (int i = 0; i < kCoordinates; ++i) {
      double lo = -kInf, hi = kInf;
      if (i == 0) lo = pelvis_x - b.pelvis_forward_band, hi = pelvis_x + b.pelvis_forward_band;
      if (i == 1)
        lo = -0.5 * step_width - b.pelvis_lateral_band,
        hi = -0.5 * step_width + b.pelvis_lateral_band;
      if (i == 2) lo = std::max(0.5, b.pelvis_height_min), hi = std::min(1.3, b.pelvis_height_max);
      if (i >= kBaseRoll && i <= kBaseYaw) lo = -torso, hi = torso;
      if (i == kBaseYaw) lo = std::max(lo, -b.pelvis_yaw), hi = std::min(hi, b.pelvis_yaw);
      if (i == kBasePitch) lo = std::max(lo, -b.pelvis_pitch), hi = std::min(hi, b.pelvis_pitch);
      if (i >= kFirstJoint) {
        const int joint = mj_name2id(model_, mjOBJ_JOINT, kJointNames[i - kFirstJoint]);
        lo = model_->jnt_range[2 * joint];
        hi = model_->jnt_range[2 * joint + 1];
        // An unloaded sole stretches its spring by m g / k (0.3 mm) past the stop that the
        // gait model lacks (ContactKinematics).
        if (is_spring(i)) lo -= kSpringStopAllowance;
        // At lift-off the trailing sole carries no load, so its spring is back at rest
        // (a compressed spring would push the unloaded sole into the ground).
        if (i == CoordinateOf(kRightSpring) && domain == Domain::kDoubleSupport && k + 1 == d.nodes)
          hi = 0.0;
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

void GaitProblem::AddBlock(std::string name, std::vector<int> variables, int rows, Vec lower,
                           Vec upper,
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
    throw std::invalid_argument("warm start has " + std::to_string(x.size()) +
                                " variables, the problem " + std::to_string(num_variables()));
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
      const Coordinates q = pattern.Position(t), qdot = pattern.Rate(t),
                        qddot = pattern.Acceleration(t);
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
    for (int k = 0; k < d.nodes; ++k)
      phi.row(k) = basis.Evaluate((hip[k] - p0) / (p1 - p0)).value.transpose();
    const Eigen::MatrixXd alpha =
        phi.completeOrthogonalDecomposition().solve(outputs);  // 8 × outputs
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
    for (int r : rows)
      values[nz++] = (plus[static_cast<size_t>(r)] - minus[static_cast<size_t>(r)]) / width;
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

Eigen::VectorXd GaitProblem::IntervalKink(const Eigen::VectorXd& x, const DomainLayout& d,
                                          int interval) {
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
        const double rate =
            x[node + DomainLayout::kQdot + CoordinateOf(kActuatedJoints[static_cast<size_t>(a)])];
        const double power = u * rate;
        total += w * (std::sqrt(power * power + eps * eps) - eps +
                      config_.cost.torque_regularisation * u * u);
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
        const int ir =
            node + DomainLayout::kQdot + CoordinateOf(kActuatedJoints[static_cast<size_t>(a)]);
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
        const int a0 = d.Node(2 * i) + DomainLayout::kQddot,
                  am = d.Node(2 * i + 1) + DomainLayout::kQddot,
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
  for (Eigen::Index i = 0; i < x.size(); ++i)
    worst = std::max({worst, lower_[i] - x[i], x[i] - upper_[i]});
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
    if (d.domain == Domain::kSingleSupport && row == kWrench)
      return name + "swing spring stop force";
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
