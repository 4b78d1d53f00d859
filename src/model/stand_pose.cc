#include "model/stand_pose.h"

#include <Eigen/Dense>
#include <stdexcept>

#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk {
namespace {

// qpos for unknowns (pelvis x, pelvis z, left hip roll).
Eigen::VectorXd PoseFor(const mjModel* model, const JointMap& map, const StandPoseOptions& options,
                        double compression, const Eigen::Vector3d& unknowns) {
  Eigen::VectorXd qpos = Eigen::VectorXd::Zero(model->nq);
  qpos[map.root_qpos + 0] = unknowns[0];
  qpos[map.root_qpos + 2] = unknowns[1];
  qpos[map.root_qpos + 3] = 1.0;
  const double half_bend = 0.5 * options.knee_bend;
  qpos[map.qpos[kLeftHipRoll]] = unknowns[2];
  qpos[map.qpos[kLeftAnkleRoll]] = -unknowns[2];
  qpos[map.qpos[kLeftHipPitch]] = -half_bend;
  qpos[map.qpos[kLeftKneePitch]] = options.knee_bend;
  qpos[map.qpos[kLeftAnklePitch]] = -half_bend;
  qpos[map.qpos[kLeftSpring]] = compression;
  // The right leg mirrors the left; the base is on the symmetry plane.
  const Eigen::VectorXd mirrored = MirrorQpos(map, qpos);
  for (int j = kRightHipYaw; j <= kRightSpring; ++j) qpos[map.qpos[j]] = mirrored[map.qpos[j]];
  return qpos;
}

}  // namespace

double StaticSpringCompression(const mjModel* model) {
  const JointMap map = MakeJointMap(model);
  const int spring = mj_name2id(model, mjOBJ_JOINT, kJointNames[kLeftSpring]);
  const int sole_body = model->jnt_bodyid[spring];
  const double weight_above =
      (model->body_subtreemass[0] - 2 * model->body_subtreemass[sole_body]) *
      -model->opt.gravity[2];
  return model->qpos_spring[map.qpos[kLeftSpring]] +
         0.5 * weight_above / model->jnt_stiffness[spring];
}

Eigen::VectorXd SolveStandPose(const mjModel* model, const StandPoseOptions& options) {
  const JointMap map = MakeJointMap(model);
  const double compression = StaticSpringCompression(model);
  DataPtr data = MakeData(model);
  const Eigen::Vector3d target(0.0, 0.5 * options.stance_width, 0.0);
  auto residual = [&](const Eigen::Vector3d& unknowns) {
    const Eigen::VectorXd qpos = PoseFor(model, map, options, compression, unknowns);
    Eigen::Map<Eigen::VectorXd>(data->qpos, model->nq) = qpos;
    mj_kinematics(model, data.get());
    return Eigen::Vector3d(
        Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * map.sole(Foot::kLeft)) - target);
  };
  Eigen::Vector3d unknowns(0.0, 1.0, 0.0);
  constexpr int kMaxIterations = 50;
  constexpr double kStep = 1e-7;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Vector3d error = residual(unknowns);
    if (error.norm() < options.tolerance)
      return PoseFor(model, map, options, compression, unknowns);
    Eigen::Matrix3d jacobian;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d perturbed = unknowns;
      perturbed[k] += kStep;
      jacobian.col(k) = (residual(perturbed) - error) / kStep;
    }
    unknowns -= jacobian.fullPivLu().solve(error);
  }
  throw std::runtime_error("SolveStandPose: Newton's method did not converge");
}

}  // namespace stonewalk
