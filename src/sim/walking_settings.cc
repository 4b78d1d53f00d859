#include "sim/walking_settings.h"

namespace stonewalk {

WalkingControllerSettings DefaultWalkingControllerSettings() {
  WalkingControllerSettings settings;
  // Measured on the built-in courses (docs/status.md): a faster output convergence than the
  // QP controller's default (ε 0.1), and a lower O2 dome (d2 0.6 m, top ≈ 2.5 cm) that the
  // planned swing clears by a margin instead of pressing against its barrier. With ε 0.07
  // the torso pitched 3–6° off its reference in the swing after a 50 cm step and no
  // course alternating 22 ↔ 50 cm passed; with 0.045 they do (0.03 loses random courses).
  settings.controller.qp.epsilon = 0.045;
  settings.controller.barrier_params.length_dome_depth = 0.6;
  // Nominal single support 0.55 s (the pendulum's nominal gait, 0.51 s, would walk at
  // 0.6 m/s): the load durations come out shorter than 0.10 s on average, and with 0.55 s
  // the measured speed over 50 flat steps was 0.604 m/s (0.632 with 0.51 s); with the
  // toe-down swing sole below it is 0.580 (0.53 s gives 0.602 but loses 3 of the 80 runs).
  settings.gait.single_support = 0.55;
  settings.timing = {0.40, 0.65, 26, 0.04};
  settings.dcm_feedback_rate = 4.0;
  settings.landing_correction_gain = 0.5;
  settings.placement_range = 0.01;
  settings.placement_limit = 0.015;
  settings.load_timing = {0.04, 0.16, 13, 0.04};
  // A late touchdown (measured: 50-120 ms late before most missed stones) left ξ far
  // ahead of its plan; the sole now meets the ground moving down at 0.2 m/s and keeps
  // descending past the planned end. The window margin takes up the O2 dome's few
  // millimetres at the height where a slightly tilted sole first touches.
  settings.touchdown_speed = 0.2;
  settings.swing_overrun = 0.2;
  settings.controller.window_margin = 0.005;
  // The ξ feedback goes on through the load part of double support, on both soles'
  // centre of pressure; and the poses stay 0.05 rad inside the joint ranges (the swing
  // ankle's pitch had reached its −0.8 rad stop mid-swing every step, and the sole then
  // landed tilted, its centre a few millimetres up).
  settings.load_feedback_rate = 4.0;
  settings.joint_limit_margin = 0.05;
  // The QP itself keeps the swing leg's joints inside their ranges (ClfEcbfQp's joint-limit
  // rows): mid-swing the torso pitches a few degrees off its reference and the world-flat
  // sole then asks the ankle for more than its −0.8 rad stop, whose impulse the QP's
  // dynamics do not predict. Measured: docs/status.md.
  settings.controller.joint_limit_inset = 0.0;
  // Those rows cannot keep the ankle off its stop when the pose itself needs it there:
  // early in the swing, knee bent and hip still back, a world-flat sole asks the ankle
  // for −0.8 rad. A toe-down swing sole (0.1 rad at 35 % of single support, flat from
  // 70 %) took the stops during 80 runs of 30 steps from 77 to 3. Measured: docs/status.md.
  settings.swing_pitch = 0.1;
  return settings;
}

}  // namespace stonewalk
