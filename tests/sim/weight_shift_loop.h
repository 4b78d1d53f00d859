// The closed loop shared by the closed-loop test and the control-tick benchmark: the
// DURUS model on its own floor from keyframe `stand`, the CLF-ECBF-QP controller with the
// hand-made weight-shift reference (left stance), domains from measured contact through
// the run loop's ContactMonitor and HybridTracker, 1 kHz control, physics at the
// model's 1 ms step.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "control/virtual_constraints.h"
#include "model/joint_map.h"
#include "model/model.h"
#include "model/mujoco_adapter.h"
#include "sim/clf_qp_controller.h"
#include "sim/contact_monitor.h"
#include "sim/hybrid_tracker.h"

namespace stonewalk::testing {

class WeightShiftLoop {
 public:
  static constexpr double kControlPeriod = 0.001;

  WeightShiftLoop()
      : model_(LoadModel(DefaultModelPath())),
        data_(MakeData(model_.get())),
        map_(MakeJointMap(model_.get())),
        monitor_(model_.get()),
        tracker_(Foot::kLeft, HybridTrackerSettings{}) {
    const mjModel* m = model_.get();
    ResetToKeyframe(m, data_.get(), "stand");
    // The reference starts at the outputs of the standing pose (left-stance frame).
    MujocoAdapter adapter(m);
    RobotState state = adapter.MakeState();
    adapter.Update(data_.get(), &state);
    VirtualConstraints constraints(map_);
    ActualOutputs start = constraints.MakeOutputs();
    constraints.Evaluate(state, Domain::kSingleSupport, Foot::kLeft, &start);
    reference_ = WeightShiftReference(start.value, start.hip_position, spec_);
    settings_.step_barriers = false;
    controller_ = std::make_unique<ClfQpController>(m, reference_, settings_);
    context_.stance = Foot::kLeft;
    context_.domain = Domain::kDoubleSupport;
    context_.domain_start_time = data_->time;
    context_.walk_speed = 0.0;
    substeps_ = static_cast<int>(std::lround(kControlPeriod / m->opt.timestep));
  }

  // One control tick: domain from the measured contact, the controller, then physics.
  HybridEvent Step(TickRecord* record) {
    const HybridEvent event =
        tracker_.Update(data_->time, monitor_.Read(model_.get(), data_.get()));
    context_.domain = tracker_.domain();
    context_.stance = tracker_.stance();
    context_.domain_start_time = tracker_.domain_start_time();
    *record = TickRecord{};
    controller_->Tick(data_.get(), context_, *record);
    for (int i = 0; i < model_->nu; ++i) {
      data_->ctrl[map_.actuator[static_cast<size_t>(i)]] = record->ctrl[i];
    }
    for (int s = 0; s < substeps_; ++s) mj_step(model_.get(), data_.get());
    return event;
  }

  const mjModel* model() const { return model_.get(); }
  mjData* data() { return data_.get(); }
  const JointMap& map() const { return map_; }
  const StepContext& context() const { return context_; }
  const WeightShiftSpec& spec() const { return spec_; }
  const GaitReference& reference() const { return reference_; }
  const ClfQpControllerSettings& settings() const { return settings_; }
  ClfQpController& controller() { return *controller_; }

 private:
  ModelPtr model_;
  DataPtr data_;
  JointMap map_;
  ContactMonitor monitor_;
  HybridTracker tracker_;
  WeightShiftSpec spec_;
  GaitReference reference_;
  ClfQpControllerSettings settings_;
  std::unique_ptr<ClfQpController> controller_;
  StepContext context_;
  int substeps_ = 2;
};

}  // namespace stonewalk::testing
