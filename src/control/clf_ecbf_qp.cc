#include "control/clf_ecbf_qp.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stonewalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ResClf MakeClf(Domain domain, const ClfEcbfQpSettings& s) {
  const int n2 = OutputCount(domain);
  const int n = 1 + 2 * n2;
  return ResClf(1, n2, s.epsilon, s.clf_state_weight * Eigen::MatrixXd::Identity(n, n));
}

void SizeProblem(QpProblem* p, int n, int m_in, double torque_limit, int nu) {
  p->H = Eigen::MatrixXd::Zero(n, n);
  p->g = Eigen::VectorXd::Zero(n);
  p->A_eq.resize(0, n);
  p->b_eq.resize(0);
  p->A_in = Eigen::MatrixXd::Zero(m_in, n);
  p->b_in = Eigen::VectorXd::Constant(m_in, -1.0);
  p->lb = Eigen::VectorXd::Constant(n, -kInf);
  p->ub = Eigen::VectorXd::Constant(n, kInf);
  p->lb.head(nu).setConstant(-torque_limit);
  p->ub.head(nu).setConstant(torque_limit);
}

// Throws std::invalid_argument when Solve's inputs do not fit the domain's CLF, each other
// or the QP's rows.
void CheckSolveInputs(const ResClf& clf, int nu, const OutputDynamics& outputs,
                      const ConstrainedDynamicsResult& dynamics, const QpContacts& contacts,
                      const StepBarriers* barriers, const SwingKinematics* swing,
                      const JointLimits* joint_limits) {
  if (outputs.eta.size() != clf.num_states() || outputs.A.cols() != nu ||
      (barriers == nullptr) != (swing == nullptr) || contacts.feet < 1 || contacts.feet > 2 ||
      dynamics.force_offset.size() < 6 * contacts.feet) {
    throw std::invalid_argument("ClfEcbfQp::Solve: inputs do not match the domain");
  }
  if (joint_limits != nullptr) {
    bool valid = joint_limits->count >= 0 && joint_limits->count <= kJointLimitRows;
    for (int i = 0; valid && i < joint_limits->count; ++i) {
      const int dof = joint_limits->joints[static_cast<size_t>(i)].dof;
      valid = dof >= 0 && dof < dynamics.qacc_offset.size();
    }
    if (!valid) throw std::invalid_argument("ClfEcbfQp::Solve: bad joint-limit rows");
  }
}

}  // namespace

SwingKinematics::SwingKinematics(int nu)
    : p_ddot_input(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, nu)) {}

void ComputeSwingKinematics(const SoleKinematics& stance, const SoleKinematics& swing,
                            const Eigen::Matrix3d& to_swing, const Eigen::VectorXd& qvel,
                            const ConstrainedDynamicsResult& dynamics, SwingKinematics* out) {
  ComputeSwingKinematics(stance.position, swing, to_swing, qvel, dynamics, out);
}

void ComputeSwingKinematics(const Eigen::Vector3d& origin, const SoleKinematics& swing,
                            const Eigen::Matrix3d& to_swing, const Eigen::VectorXd& qvel,
                            const ConstrainedDynamicsResult& dynamics, SwingKinematics* out) {
  out->p = to_swing * (swing.position - origin);
  // The stance sole's velocity and acceleration are zero under its constraint.
  out->p_dot.noalias() = to_swing * (swing.jacobian.topRows<3>() * qvel);
  const Eigen::Vector3d swing_acc_drift =
      swing.jacobian.topRows<3>() * dynamics.qacc_offset + swing.jdot_qdot.head<3>();
  out->p_ddot_drift.noalias() = to_swing * swing_acc_drift;
  // In place, column by column: the nested product would need a heap temporary.
  out->p_ddot_input.noalias() = swing.jacobian.topRows<3>() * dynamics.qacc_gain;
  for (Eigen::Index c = 0; c < out->p_ddot_input.cols(); ++c) {
    const Eigen::Vector3d column = to_swing * out->p_ddot_input.col(c);
    out->p_ddot_input.col(c) = column;
  }
}

ClfEcbfQp::ClfEcbfQp(int nu, const ClfEcbfQpSettings& settings)
    : nu_(nu),
      settings_(settings),
      clf_{MakeClf(Domain::kDoubleSupport, settings), MakeClf(Domain::kSingleSupport, settings)},
      solver_(nu + 2, 0, kInequalities, settings.solver),
      fallback_solver_(nu + 2, 0, 1, settings.solver),
      empty_input_(3, 0),
      wrench_row_(Eigen::RowVectorXd::Zero(nu)),
      normal_row_(Eigen::RowVectorXd::Zero(nu)),
      sole_contact_(SoleFrameContactConstraint(settings.contact)) {
  if (!(settings.clf_penalty > 0.0 && settings.gamma_penalty > 0.0 && settings.torque_limit > 0.0 &&
        settings.torque_regularisation > 0.0)) {
    throw std::invalid_argument("ClfEcbfQp: penalties, limit and regularisation must be > 0");
  }
  SizeProblem(&problem_, nu + 2, kInequalities, settings.torque_limit, nu);
  SizeProblem(&fallback_problem_, nu + 2, 1, settings.torque_limit, nu);
  for (size_t d = 0; d < 2; ++d) {
    p_eta_[d] = Eigen::VectorXd::Zero(clf_[d].num_states());
    f_eta_[d] = Eigen::VectorXd::Zero(clf_[d].num_states());
    lie_g_[d] = Eigen::RowVectorXd::Zero(clf_[d].num_outputs());
  }
  result_.u = Eigen::VectorXd::Zero(nu);
  result_.h.fill(kNaN);
  result_.B.fill(kNaN);
}

void ClfEcbfQp::AddWrenchCost(int foot, const Eigen::Matrix<double, 6, 1>& direction, double weight,
                              const ConstrainedDynamicsResult& dynamics) {
  wrench_row_.setZero();
  AddWrenchRowCost(AccumulateWrenchRow(foot, direction, dynamics), weight);
}

double ClfEcbfQp::AccumulateWrenchRow(int foot, const Eigen::Matrix<double, 6, 1>& direction,
                                      const ConstrainedDynamicsResult& dynamics) {
  const int block = 6 * foot;
  wrench_row_.noalias() += direction.transpose() * dynamics.force_gain.middleRows<6>(block);
  return direction.dot(dynamics.force_offset.segment<6>(block));
}

void ClfEcbfQp::AddWrenchRowCost(double offset, double weight) {
  problem_.H.topLeftCorner(nu_, nu_).noalias() +=
      (2.0 * weight) * wrench_row_.transpose() * wrench_row_;
  problem_.g.head(nu_).noalias() += (2.0 * weight * offset) * wrench_row_.transpose();
}

// Normal force [N] a sole must be able to reach above its floor to keep its contact rows.
constexpr double kUncontrollableForce = 1.0;

void ClfEcbfQp::AddContactRows(int foot, const Eigen::Matrix3d& rotation, double min_normal_force,
                               const ConstrainedDynamicsResult& dynamics, int first_row) {
  const int block = 6 * foot;
  // A sole held up by its passive spring has a normal force the input cannot change
  // (the spring sets it). When that force is below the floor, no u satisfies these rows;
  // they are left out and the sole is left to the simulator (it is about to lift off or
  // has just touched down).
  const Eigen::Vector3d normal = rotation.col(2);
  const double normal_offset = normal.dot(dynamics.force_offset.segment<3>(block));
  normal_row_.noalias() = normal.transpose() * dynamics.force_gain.middleRows<3>(block);
  const double normal_reach = normal_row_.lpNorm<1>() * settings_.torque_limit;
  if (normal_offset + normal_reach < min_normal_force + kUncontrollableForce) {
    problem_.A_in.middleRows(first_row, kContactRowsPerFoot).setZero();
    problem_.b_in.segment(first_row, kContactRowsPerFoot).setConstant(-1.0);
    return;
  }
  // Each row cᵀ w ≥ d of the sole-frame wrench w = [f; m]; λ holds [f; m] in world
  // coordinates, so the row on λ is [R c_f; R c_m].
  for (int k = 0; k < kContactRowsPerFoot; ++k) {
    const Eigen::Matrix<double, 1, 6> sole_row = sole_contact_.rows.row(k);
    Eigen::Matrix<double, 6, 1> world;
    world.head<3>() = rotation * sole_row.head<3>().transpose();
    world.tail<3>() = rotation * sole_row.tail<3>().transpose();
    problem_.A_in.row(first_row + k).head(nu_).noalias() =
        world.transpose() * dynamics.force_gain.middleRows<6>(block);
    problem_.A_in(first_row + k, nu_) = 0.0;
    problem_.A_in(first_row + k, nu_ + 1) = 0.0;
    const double bound = k == kContactNormal ? min_normal_force : sole_contact_.bounds(k);
    problem_.b_in(first_row + k) = bound - world.dot(dynamics.force_offset.segment<6>(block));
  }
}

void ClfEcbfQp::AddJointLimitRows(const JointLimits* joint_limits,
                                  const ConstrainedDynamicsResult& dynamics, int first_row) {
  const JointLimitParams& params = settings_.joint_limits;
  const int count = joint_limits != nullptr ? joint_limits->count : 0;
  for (int i = 0; i < kJointLimitRows; ++i) {
    const int row = first_row + i;
    problem_.A_in.row(row).setZero();
    problem_.b_in(row) = -1.0;  // inert: 0 ≥ −1
    if (i >= count) continue;
    const JointLimitState& joint = joint_limits->joints[static_cast<size_t>(i)];
    // s = +1 for the lower limit (h = q − lower), −1 for the upper (h = upper − q).
    const double to_lower = joint.position - joint.lower;
    const double to_upper = joint.upper - joint.position;
    const double sign = to_lower <= to_upper ? 1.0 : -1.0;
    const double h = std::min(to_lower, to_upper);
    if (h > params.activation) continue;
    const double h_dot = sign * joint.velocity;
    // s·(a_q + B_q u)_j + (β + γ)ḣ + βγh ≥ 0.
    problem_.A_in.row(row).head(nu_) = sign * dynamics.qacc_gain.row(joint.dof);
    problem_.b_in(row) = -sign * dynamics.qacc_offset(joint.dof) -
                         (params.beta + params.gamma) * h_dot - params.beta * params.gamma * h;
  }
}

const ClfEcbfQpResult& ClfEcbfQp::Solve(Domain domain, const OutputDynamics& outputs,
                                        const ConstrainedDynamicsResult& dynamics,
                                        const QpContacts& contacts, const StepBarriers* barriers,
                                        const SwingKinematics* swing,
                                        const JointLimits* joint_limits) {
  const size_t d = static_cast<size_t>(domain);
  CheckSolveInputs(clf_[d], nu_, outputs, dynamics, contacts, barriers, swing, joint_limits);
  SetCost(outputs, dynamics, contacts);
  const double V = SetClfRow(domain, outputs);

  // Contact rows; the second foot's rows are inert (0 ≥ −1) in single support.
  for (int foot = 0; foot < 2; ++foot) {
    const int first = 1 + foot * kContactRowsPerFoot;
    if (foot < contacts.feet) {
      AddContactRows(foot, contacts.rotation[static_cast<size_t>(foot)],
                     contacts.min_normal_force[static_cast<size_t>(foot)], dynamics, first);
    } else {
      problem_.A_in.middleRows(first, kContactRowsPerFoot).setZero();
      problem_.b_in.segment(first, kContactRowsPerFoot).setConstant(-1.0);
    }
  }

  SetStepBarrierRows(barriers, swing);
  AddJointLimitRows(joint_limits, dynamics, kBarrierRow + 4);
  SolveAndStoreCommand(V, barriers != nullptr);
  return result_;
}

void ClfEcbfQp::SetCost(const OutputDynamics& outputs, const ConstrainedDynamicsResult& dynamics,
                        const QpContacts& contacts) {
  // Cost of eq. (9)/(24): ½xᵀHx + gᵀx with H = 2AᵀA + 2ρI, 2p, 2pγ and g = 2AᵀL²f.
  auto H = problem_.H.topLeftCorner(nu_, nu_);
  H.noalias() = 2.0 * outputs.A.transpose() * outputs.A;
  H.diagonal().array() += 2.0 * settings_.torque_regularisation;
  problem_.H(nu_, nu_) = 2.0 * settings_.clf_penalty;
  problem_.H(nu_ + 1, nu_ + 1) = 2.0 * settings_.gamma_penalty;
  problem_.g.head(nu_).noalias() = 2.0 * outputs.A.transpose() * outputs.drift;
  if (contacts.feet == 2) {
    for (int foot = 0; foot < 2; ++foot) {
      const Eigen::Matrix3d& rotation = contacts.rotation[static_cast<size_t>(foot)];
      for (int axis = 0; axis < 3; ++axis) {
        Eigen::Matrix<double, 6, 1> direction = Eigen::Matrix<double, 6, 1>::Zero();
        direction.tail<3>() = rotation.col(axis);
        AddWrenchCost(foot, direction, settings_.sole_moment_weight, dynamics);
        if (axis == 2) continue;
        direction.setZero();
        direction.head<3>() = rotation.col(axis);
        AddWrenchCost(foot, direction, settings_.sole_shear_weight, dynamics);
      }
    }
  }
  if (contacts.track_cop) AddCopCost(contacts, dynamics);
}

void ClfEcbfQp::AddCopCost(const QpContacts& contacts, const ConstrainedDynamicsResult& dynamics) {
  // The feet's net moment about the target point c has no component along the first
  // sole's x and y axes a when the centre of pressure is at c: Σ (m_i + r_i × f_i)·a = 0
  // with r_i = p_i − c, and (r × f)·a = f·(a × r). One foot: m = (py f_z, −px f_z).
  const Eigen::Matrix3d& rotation = contacts.rotation[0];
  const Eigen::Vector3d target =
      contacts.position[0] + rotation * Eigen::Vector3d(contacts.cop.x(), contacts.cop.y(), 0.0);
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::Vector3d a = rotation.col(axis);
    wrench_row_.setZero();
    double offset = 0.0;
    for (int foot = 0; foot < contacts.feet; ++foot) {
      Eigen::Matrix<double, 6, 1> direction;
      direction << a.cross(contacts.position[static_cast<size_t>(foot)] - target), a;
      offset += AccumulateWrenchRow(foot, direction, dynamics);
    }
    AddWrenchRowCost(offset, contacts.cop_weight);
  }
}

double ClfEcbfQp::SetClfRow(Domain domain, const OutputDynamics& outputs) {
  // CLF row (10): −L_G V A u + δ ≥ (λ/ε)V + L_F V + L_G V L²f.
  const size_t d = static_cast<size_t>(domain);
  const ResClf& clf = clf_[d];
  Eigen::VectorXd& p_eta = p_eta_[d];
  Eigen::RowVectorXd& lie_g = lie_g_[d];
  p_eta.noalias() = clf.P_eps * outputs.eta;
  const double V = outputs.eta.dot(p_eta);
  f_eta_[d].noalias() = clf.F * outputs.eta;
  const double lie_f = 2.0 * f_eta_[d].dot(p_eta);  // ηᵀ(FᵀP_ε + P_εF)η
  lie_g.noalias() = 2.0 * p_eta.transpose() * clf.G;
  problem_.A_in.row(0).head(nu_).noalias() = -lie_g * outputs.A;
  problem_.A_in(0, nu_) = 1.0;
  problem_.A_in(0, nu_ + 1) = 0.0;
  problem_.b_in(0) = (clf.rate / clf.epsilon) * V + lie_f + lie_g.dot(outputs.drift);
  return V;
}

void ClfEcbfQp::SetStepBarrierRows(const StepBarriers* barriers, const SwingKinematics* swing) {
  // ECBF rows (16)/(25): ḧ = a + b·u gives b·u − B·δγ ≥ −(a + βḣ + γd B).
  result_.h.fill(kNaN);
  result_.B.fill(kNaN);
  if (barriers == nullptr) {
    problem_.A_in.middleRows(kBarrierRow, 4).setZero();
    problem_.b_in.segment(kBarrierRow, 4).setConstant(-1.0);
    problem_.lb(nu_ + 1) = -kInf;
    problem_.ub(nu_ + 1) = kInf;
    return;
  }
  const StepBarrierValues values = barriers->Evaluate(swing->p);
  for (int i = 0; i < 4; ++i) {
    const BarrierValue& value = values[static_cast<size_t>(i)];
    // The input part ∇h·p̈_u is formed here, in place; the drift part and B come
    // from PositionBarrierInput and BuildEcbfConstraint with an empty input matrix.
    const EcbfInput input =
        PositionBarrierInput(value, swing->p_dot, swing->p_ddot_drift, empty_input_);
    const EcbfConstraint row = BuildEcbfConstraint(input, settings_.ecbf);
    problem_.A_in.row(kBarrierRow + i).head(nu_).noalias() =
        value.gradient.transpose() * swing->p_ddot_input;
    problem_.A_in(kBarrierRow + i, nu_) = 0.0;
    problem_.A_in(kBarrierRow + i, nu_ + 1) = -row.a_gamma;
    problem_.b_in(kBarrierRow + i) = -row.b;
    result_.h[static_cast<size_t>(i)] = value.value;
    result_.B[static_cast<size_t>(i)] = row.barrier;
    problem_.lb(nu_ + 1) = row.gamma_slack_min;
    problem_.ub(nu_ + 1) = row.gamma_slack_max;
  }
}

void ClfEcbfQp::SolveAndStoreCommand(double V, bool with_barriers) {
  const QpResult& qp = solver_.Solve(problem_);
  result_.V = V;
  result_.status = qp.status;
  result_.iterations = qp.iterations;
  result_.fallback = qp.status != QpStatus::kOptimal;
  const QpResult* used = &qp;
  if (result_.fallback) {
    // The reduced QP: same cost and torque bounds, the CLF row only (δ makes it feasible).
    fallback_problem_.H = problem_.H;
    fallback_problem_.g = problem_.g;
    fallback_problem_.A_in.row(0) = problem_.A_in.row(0);
    fallback_problem_.b_in(0) = problem_.b_in(0);
    used = &fallback_solver_.Solve(fallback_problem_);
  }
  result_.torque_excess = 0.0;
  if (used->status == QpStatus::kOptimal && used->x.allFinite()) {
    result_.torque_excess =
        std::max(0.0, used->x.head(nu_).cwiseAbs().maxCoeff() - settings_.torque_limit);
    result_.u =
        used->x.head(nu_).cwiseMax(-settings_.torque_limit).cwiseMin(settings_.torque_limit);
    result_.delta = used->x(nu_);
    result_.delta_gamma = used == &qp ? used->x(nu_ + 1) : 0.0;
    result_.barriers_active = 0;
    if (with_barriers && used == &qp) {
      for (int constraint : qp.active_set) {
        result_.barriers_active += constraint >= kBarrierRow && constraint < kBarrierRow + 4;
      }
    }
  } else {
    // Hold the previous command (already finite and within bounds).
    result_.delta = kNaN;
    result_.delta_gamma = kNaN;
  }
}

}  // namespace stonewalk
