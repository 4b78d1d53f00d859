#include "sim/world_mismatch.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "model/joint_map.h"

namespace stonewalk {
namespace {

int Require(const mjModel* m, mjtObj type, const char* name, const std::string& source,
            const char* key) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw InputError(source, 0, key, std::string("the model has no '") + name + "'");
  return id;
}

}  // namespace

void ApplyModelMismatch(const ModelMismatch& mismatch, const std::string& source, mjModel* m) {
  if (mismatch.mass_scale != 1.0) {
    const int torso = Require(m, mjOBJ_BODY, "torso", source, "model.mass_scale");
    m->body_mass[torso] *= mismatch.mass_scale;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * torso + k] *= mismatch.mass_scale;
  }
  if (mismatch.friction != 1.0) {
    for (const char* foot : {"left_foot", "right_foot"}) {
      m->geom_friction[3 * Require(m, mjOBJ_GEOM, foot, source, "model.friction")] =
          mismatch.friction;
    }
  }
  if (mismatch.spring_stiffness_scale != 1.0) {
    for (Joint spring : {kLeftSpring, kRightSpring}) {
      const int joint =
          Require(m, mjOBJ_JOINT, kJointNames[spring], source, "model.spring_stiffness_scale");
      m->jnt_stiffness[joint] *= mismatch.spring_stiffness_scale;
    }
  }
  if (mismatch.torque_limit_scale != 1.0) {
    for (int i = 0; i < 2 * m->nu; ++i) {
      m->actuator_ctrlrange[i] *= mismatch.torque_limit_scale;
      m->actuator_forcerange[i] *= mismatch.torque_limit_scale;
    }
  }
}

SensedState::SensedState(const mjModel* nominal, const SensingSettings& settings,
                         std::uint64_t seed)
    : model_(nominal),
      settings_(settings),
      data_(MakeData(nominal)),
      times_(static_cast<size_t>(settings.latency_ticks + 1), 0.0),
      qpos_(static_cast<size_t>(settings.latency_ticks + 1),
            std::vector<mjtNum>(static_cast<size_t>(nominal->nq))),
      qvel_(static_cast<size_t>(settings.latency_ticks + 1),
            std::vector<mjtNum>(static_cast<size_t>(nominal->nv))),
      random_(seed) {
  for (int j = 0; j < nominal->njnt; ++j) {
    if (nominal->jnt_type[j] == mjJNT_HINGE) hinge_qpos_.push_back(nominal->jnt_qposadr[j]);
    if (nominal->jnt_type[j] == mjJNT_FREE && free_qpos_ < 0) free_qpos_ = nominal->jnt_qposadr[j];
  }
}

const mjData* SensedState::Sense(const mjData* world) {
  const mjModel* m = model_;
  const size_t depth = times_.size();
  const size_t slot = static_cast<size_t>(next_);
  times_[slot] = world->time;
  mju_copy(qpos_[slot].data(), world->qpos, m->nq);
  mju_copy(qvel_[slot].data(), world->qvel, m->nv);
  next_ = static_cast<int>((slot + 1) % depth);
  recorded_ = std::min(recorded_ + 1, static_cast<int>(depth));
  // The oldest of the recorded states: latency_ticks ago once the buffer is full.
  const size_t oldest = recorded_ < static_cast<int>(depth) ? 0 : static_cast<size_t>(next_);
  mjData* d = data_.get();
  d->time = times_[oldest];
  mju_copy(d->qpos, qpos_[oldest].data(), m->nq);
  mju_copy(d->qvel, qvel_[oldest].data(), m->nv);
  if (settings_.joint_noise > 0.0) {
    for (int adr : hinge_qpos_) d->qpos[adr] += settings_.joint_noise * normal_(random_);
  }
  if (settings_.imu_noise > 0.0 && free_qpos_ >= 0) {
    // The free joint's quaternion (after its position) turned by a small random rotation.
    mjtNum rotation[3];
    for (mjtNum& r : rotation) r = settings_.imu_noise * normal_(random_);
    mju_quatIntegrate(d->qpos + free_qpos_ + 3, rotation, 1.0);
  }
  mj_forward(m, d);
  return d;
}

}  // namespace stonewalk
