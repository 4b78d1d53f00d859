// The `stand` keyframe of durus.xml (src/model/stand_pose.h): it is the solved standing
// pose, both soles flat on z = 0 at (0, ±stance_width / 2), springs at their static
// compression, and it is mirror-symmetric.
#include "model/stand_pose.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <cmath>

#include "model/joint_map.h"
#include "model/model.h"
#include "model/symmetry.h"

namespace stonewalk {
namespace {

TEST(StandPose, KeyframeIsTheSolvedPose) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  const int key = mj_name2id(m, mjOBJ_KEY, "stand");
  ASSERT_GE(key, 0);
  const Eigen::VectorXd solved = SolveStandPose(m);
  const Eigen::Map<const Eigen::VectorXd> keyframe(m->key_qpos + key * m->nq, m->nq);
  // The keyframe is printed with 6 decimals.
  EXPECT_LT((solved - keyframe).cwiseAbs().maxCoeff(), 1e-6 + 1e-9);
}

TEST(StandPose, SolesFlatOnTheGroundAtHalfStanceWidth) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  ResetToKeyframe(m, d, "stand");
  const JointMap map = MakeJointMap(m);
  const StandPoseOptions options;
  for (Foot side : {Foot::kLeft, Foot::kRight}) {
    SCOPED_TRACE(ToString(side));
    const Eigen::Vector3d p(d->site_xpos + 3 * map.sole(side));
    const double y = (side == Foot::kLeft ? 0.5 : -0.5) * options.stance_width;
    EXPECT_NEAR((p - Eigen::Vector3d(0.0, y, 0.0)).norm(), 0.0, 2e-6);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat +
                                                                           9 * map.sole(side));
    EXPECT_NEAR((R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-5);  // level, no yaw
    EXPECT_NEAR(d->qpos[map.qpos[LegJointOf(side, kSpring)]], StaticSpringCompression(m), 1e-6);
    EXPECT_NEAR(d->qpos[map.qpos[LegJointOf(side, kKneePitch)]], options.knee_bend, 1e-6);
  }
  // Each spring carries half the weight above the two soles: k * s = (M - 2 m_sole) g / 2.
  const double compression = StaticSpringCompression(m);
  const int spring = mj_name2id(m, mjOBJ_JOINT, "left_spring");
  const double above = m->body_subtreemass[0] - 2 * m->body_subtreemass[map.foot_body[0]];
  EXPECT_NEAR(m->jnt_stiffness[spring] * compression, 0.5 * above * -m->opt.gravity[2], 1e-6);
  // Pelvis upright above the midpoint of the soles.
  EXPECT_NEAR(d->qpos[map.root_qpos + 1], 0.0, 1e-9);
  EXPECT_NEAR(std::abs(d->qpos[map.root_qpos + 3]), 1.0, 1e-9);
  const Eigen::Map<const Eigen::VectorXd> qpos(d->qpos, m->nq);
  EXPECT_LT((MirrorQpos(map, qpos) - qpos).cwiseAbs().maxCoeff(), 1e-6);
}

// Mirror symmetry of the whole model's dynamics: the mirrored state under mirrored
// torques accelerates as the mirror image (base in the air, no contact).
TEST(Symmetry, MirroredStateHasMirroredAccelerations) {
  ModelPtr model = LoadModel(DefaultModelPath());
  const mjModel* m = model.get();
  DataPtr data = MakeData(m);
  mjData* d = data.get();
  const JointMap map = MakeJointMap(m);
  Eigen::VectorXd qpos = Eigen::Map<const Eigen::VectorXd>(m->key_qpos, m->nq);
  qpos[map.root_qpos + 2] += 1.0;  // lifted clear of the floor
  Eigen::VectorXd qvel(m->nv);
  Eigen::VectorXd ctrl(m->nu);
  for (int i = 0; i < m->nv; ++i) qvel[i] = 0.3 * std::sin(1.7 * i + 0.4);
  for (int i = 0; i < m->nu; ++i) ctrl[i] = 40.0 * std::cos(2.3 * i + 0.1);
  for (int j = 0; j < kJointCount; ++j) qpos[map.qpos[j]] += 0.05 * std::sin(3.1 * j);
  qpos[map.qpos[kLeftSpring]] = 0.010;
  qpos[map.qpos[kRightSpring]] = 0.004;
  // Base turned 0.1 rad about an axis with roll, pitch and yaw parts.
  const Eigen::Quaterniond tilt(
      Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.3, 0.5, 0.8).normalized()));
  qpos.segment<4>(map.root_qpos + 3) << tilt.w(), tilt.x(), tilt.y(), tilt.z();

  const auto acceleration = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& u) {
    mj_resetData(m, d);
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = q;
    Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = v;
    Eigen::Map<Eigen::VectorXd>(d->ctrl, m->nu) = u;
    mj_forward(m, d);
    EXPECT_EQ(d->ncon, 0);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(d->qacc, m->nv));
  };
  const Eigen::VectorXd qacc = acceleration(qpos, qvel, ctrl);
  const Eigen::VectorXd mirrored_qacc =
      acceleration(MirrorQpos(map, qpos), MirrorQvel(map, qvel), MirrorCtrl(ctrl));
  EXPECT_LT((MirrorQvel(map, qacc) - mirrored_qacc).cwiseAbs().maxCoeff(),
            1e-8 * (1.0 + qacc.cwiseAbs().maxCoeff()));
}

}  // namespace
}  // namespace stonewalk
