#include "sim/run_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/json_file.h"
#include "core/process_memory.h"
#include "core/statistics.h"
#include "model/model.h"
#include "model/scene.h"
#include "run_files/stones_json.h"
#include "sim/contact_monitor.h"
#include "sim/fault_injector.h"
#include "sim/fault_monitor.h"
#include "sim/hybrid_tracker.h"
#include "sim/physics_tick.h"
#include "sim/trace_writer.h"
#include "sim/world_mismatch.h"
#include "terrain/course_mesh_export.h"
#include "terrain/polygon.h"
#include "terrain/stones_mjcf.h"

namespace stonewalk {
namespace {

constexpr const char* kStandKeyframe = "stand";

Foot ToFoot(terrain::Foot f) { return f == terrain::Foot::kLeft ? Foot::kLeft : Foot::kRight; }

// Median and 99th percentile of a sample; zeros when empty.
std::pair<double, double> MedianP99(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  return {Percentile(v, 0.5), Percentile(v, 0.99)};
}

// True when every corner of the sole (site frame, half sizes from the course spec)
// lies on the polygon.
bool SoleOnPolygon(const mjData* d, int site, const terrain::CourseSpec& spec,
                   const terrain::Polygon& top) {
  const mjtNum* p = d->site_xpos + 3 * site;
  const mjtNum* r = d->site_xmat + 9 * site;  // row-major, columns are the site axes
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const double lx = sx * spec.foot_length / 2, ly = sy * spec.foot_width / 2;
      const Eigen::Vector2d corner(p[0] + r[0] * lx + r[1] * ly, p[1] + r[3] * lx + r[4] * ly);
      if (!terrain::ContainsPoint(top, corner, 1e-6)) return false;
    }
  }
  return true;
}

// The state at a touchdown, relative to the sole that landed: the pose (pelvis position
// from the sole centre, pelvis orientation, joint angles) and every velocity. Touchdowns
// of the same foot compare directly (no relabelling); their difference is the
// step-to-step change of a limit cycle, zero once it has settled.
struct TouchdownState {
  std::vector<double> pose, velocity;
};

TouchdownState ReadTouchdownState(const mjModel* m, const mjData* d, int pelvis, int site) {
  TouchdownState x;
  for (int k = 0; k < 3; ++k) x.pose.push_back(d->xpos[3 * pelvis + k] - d->site_xpos[3 * site + k]);
  for (int k = 3; k < m->nq; ++k) x.pose.push_back(d->qpos[k]);
  x.velocity.assign(d->qvel, d->qvel + m->nv);
  return x;
}

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double out = 0.0;
  for (size_t i = 0; i < a.size(); ++i) out = std::max(out, std::abs(a[i] - b[i]));
  return out;
}

// The largest of the last ten entries (null when empty).
nlohmann::json MaxOfLastTen(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  return *std::max_element(v.end() - static_cast<long>(std::min<size_t>(v.size(), 10)), v.end());
}

// Touchdown counts at which the run records its resident set size.
bool IsMemoryCheckpoint(size_t touchdowns) {
  return touchdowns == 10 || touchdowns == 50 || touchdowns % 100 == 0;
}

}  // namespace

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFell:
      return "fell";
    case RunStatus::kMissedStone:
      return "missed_stone";
    case RunStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

terrain::CourseSpec CourseSpecFor(const Scenario& scenario) {
  terrain::CourseSpec spec;
  spec.seed = scenario.terrain.seed;
  spec.steps = scenario.walk.steps;
  spec.tolerance = scenario.terrain.tolerance;
  spec.length = {scenario.terrain.length.min, scenario.terrain.length.max};
  spec.width = {scenario.terrain.width.min, scenario.terrain.width.max};
  spec.targets = scenario.terrain.targets;
  spec.source = scenario.source;
  return spec;
}

RunOutcome SimulateRun(const Scenario& scenario, const RunSettings& settings,
                       const ControllerFactory& make_controller, const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::exists(settings.robot_xml)) {
    throw InputError(settings.robot_xml, 0, "model", "model file not found");
  }
  const auto wall_start = std::chrono::steady_clock::now();

  // The course and the exact scene that is simulated.
  const terrain::Course course = terrain::GenerateCourse(CourseSpecFor(scenario));
  const terrain::MjcfFragments stones = terrain::StonesToMjcf(course);
  const std::string scene_path = (fs::path(dir) / "scene.xml").string();
  {
    std::ofstream(scene_path, std::ios::binary)
        << ComposeSceneXml(settings.robot_xml, stones.assets, stones.worldbody, false);
  }
  WriteJson((fs::path(dir) / "stones.json").string(), run_files::StonesToJson(course));
  terrain::ExportCourseGlb(course, (fs::path(dir) / "course.glb").string());

  ModelPtr model = LoadModel(scene_path);
  // [model]: the world differs from the controller's model, which is loaded apart.
  ModelPtr controller_model;
  if (!scenario.model.nominal()) {
    controller_model = LoadModel(scene_path);
    ApplyModelMismatch(scenario.model, scenario.source, model.get());
  }
  const mjModel* m = model.get();
  DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int key = mj_name2id(m, mjOBJ_KEY, kStandKeyframe);
  if (key < 0) throw InputError(settings.robot_xml, 0, "keyframe", "no keyframe 'stand'");
  mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);

  const std::array<int, 2> sole_site = {mj_name2id(m, mjOBJ_SITE, "left_sole"),
                                        mj_name2id(m, mjOBJ_SITE, "right_sole")};
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  const auto sole_xy = [&](Foot f) {
    const mjtNum* p = d->site_xpos + 3 * sole_site[static_cast<size_t>(f)];
    return Eigen::Vector2d(p[0], p[1]);
  };

  std::unique_ptr<Controller> controller =
      make_controller(controller_model ? controller_model.get() : m, course);
  // [sensing]: the controller reads a delayed, noisy state of its own model.
  std::optional<SensedState> sensed;
  if (!scenario.sensing.exact()) {
    sensed.emplace(controller_model ? controller_model.get() : m, scenario.sensing, scenario.terrain.seed);
  }
  PhysicsTick physics(m);
  ContactMonitor monitor(m);
  FaultMonitor faults(m);
  FaultInjector injector(m, scenario.injections, scenario.source);
  // Step 0 is made by the foot of stone 0; the other foot stands.
  const Foot first_swing = ToFoot(course.stones.front().foot);
  HybridTracker tracker(Other(first_swing), HybridTrackerSettings{});
  TraceWriter trace((fs::path(dir) / "trace.csv").string(),
                    (fs::path(dir) / "timing.csv").string(), m);

  if (settings.observer) settings.observer->OnStart(m);

  StepContext context;
  context.stance = tracker.stance();
  context.tolerance = course.spec.tolerance;
  context.walk_speed = scenario.walk.speed;
  const auto aim_at = [&](int step) {
    const size_t i = static_cast<size_t>(step);
    context.target = course.stones[i].target;
    context.has_next_target = i + 1 < course.stones.size();
    if (context.has_next_target) context.next_target = course.stones[i + 1].target;
  };
  aim_at(0);
  context.stance_sole = sole_xy(context.stance);

  const int planned = static_cast<int>(course.stones.size());
  const int substeps = std::max(1, static_cast<int>(std::lround(settings.control_period /
                                                                m->opt.timestep)));
  double time_limit = settings.initial_time_budget + settings.time_per_step * planned;
  RunStatus status = RunStatus::kTimeout;
  std::string failure_reason;
  double failure_time = kNotApplicable;
  double end_time = std::numeric_limits<double>::infinity();

  std::vector<TouchdownRow> touchdowns;
  std::vector<TouchdownState> touchdown_states;
  // Per touchdown from the third, against the same foot's last one (two touchdowns before).
  std::vector<double> pose_change, velocity_change;
  nlohmann::json rss_kib = nlohmann::json::object();
  std::vector<double> qp_times;
  std::vector<double> tick_times;  // the controller's Tick, wall [µs]
  long tick_allocations = 0;
  int qp_failures = 0, ticks = 0;
  // Ticks whose QP solution lay outside the torque limits before the clamp (more than
  // round-off), and the largest excess [N·m].
  int torque_clamped_ticks = 0;
  double max_torque_excess = 0.0;
  // Single-support ticks, those with an ECBF row active, and ticks with δγ ≠ 0.
  int single_support_ticks = 0, barrier_active_ticks = 0, delta_gamma_ticks = 0;
  // Effort while walking (start to the last touchdown): Σ‖u‖ over ticks and the
  // mechanical work ∫ Σ|u_i q̇_i| dt of the motors (gear 1), for the cost of transport.
  double torque_norm_sum = 0.0, motor_work = 0.0;
  int effort_ticks = 0;
  const double start_x = d->xpos[3 * pelvis];
  double walked_x = 0.0;
  std::array<double, 4> h_min;
  h_min.fill(std::numeric_limits<double>::infinity());
  double next_progress = 0.0;
  TickRecord record;
  const auto loop_start = std::chrono::steady_clock::now();
  // A non-finite state ends the run (status fell) with the fault as its failure; the
  // run's time is the fault's (a MuJoCo reset would have put it back to 0).
  const auto end_on_fault = [&](const FaultEvent& fault) {
    status = RunStatus::kFell;
    failure_reason = fault.kind + ": " + fault.detail;
    failure_time = fault.t;
    d->time = fault.t;
  };

  while (d->time < std::min(time_limit, end_time)) {
    if (settings.interrupted && settings.interrupted()) break;
    // mj_step leaves M, the Jacobians and the contact forces one physics step older than
    // qpos/qvel; recompute them so contact tracking and the controller see one state
    // (physics.Step reuses what does not depend on the new ctrl). A non-finite state is
    // caught before Forward's state checks would reset it silently; CheckStep reports
    // such a reset too.
    for (const std::string& what : injector.Apply(d)) {
      faults.Record("injection", what, d->time, context.step);
    }
    if (const FaultEvent* fault = faults.CheckState(m, d, context.step)) {
      end_on_fault(*fault);
      break;
    }
    const double read_time = d->time;
    physics.Forward(d);
    if (const FaultEvent* fault = faults.CheckStep(m, d, read_time, context.step)) {
      end_on_fault(*fault);
      break;
    }
    const ContactSummary contacts = monitor.Read(m, d);
    const HybridEvent event = tracker.Update(d->time, contacts);
    if (event == HybridEvent::kTouchdown && !context.course_done) {
      const Foot foot = tracker.stance();  // the foot that just landed
      const terrain::Stone& stone = course.stones[static_cast<size_t>(context.step)];
      const Eigen::Vector2d sole = sole_xy(foot);
      const FootContact& fc = contacts.feet[static_cast<size_t>(foot)];
      TouchdownRow row;
      row.step = context.step;
      row.foot = foot;
      row.t = d->time;
      row.target_length = stone.target_length;
      row.target_width = stone.target_width;
      row.length = sole.x() - context.stance_sole.x();
      row.width = std::abs(sole.y() - context.stance_sole.y());
      row.length_error = sole.x() - stone.target.x();
      row.width_error = sole.y() - stone.target.y();
      row.within_tolerance = std::abs(row.length_error) <= stone.tolerance + 1e-9 &&
                             std::abs(row.width_error) <= stone.tolerance + 1e-9;
      row.on_stone = fc.surface == Surface::kStone && foot == ToFoot(stone.foot) &&
                     SoleOnPolygon(d, sole_site[static_cast<size_t>(foot)], course.spec,
                                   stone.support_polygon);
      touchdowns.push_back(row);
      touchdown_states.push_back(
          ReadTouchdownState(m, d, pelvis, sole_site[static_cast<size_t>(foot)]));
      if (touchdown_states.size() >= 3) {
        const TouchdownState& now = touchdown_states.back();
        const TouchdownState& before = touchdown_states[touchdown_states.size() - 3];
        pose_change.push_back(MaxAbsDifference(now.pose, before.pose));
        velocity_change.push_back(MaxAbsDifference(now.velocity, before.velocity));
      }
      if (IsMemoryCheckpoint(touchdowns.size())) {
        rss_kib[std::to_string(touchdowns.size())] = ResidentSetKib();
      }
      if (settings.observer) settings.observer->OnTouchdown(row);
      if (!row.on_stone) {
        status = RunStatus::kMissedStone;
        failure_reason = "touchdown of step " + std::to_string(row.step) + " not on its stone";
        failure_time = d->time;
        break;
      }
      context.stance_sole = sole;
      ++context.step;
      if (context.step == planned) {
        context.course_done = true;
        end_time = d->time + settings.settle_time;
      } else {
        aim_at(context.step);
      }
    }
    context.domain = tracker.domain();
    context.stance = tracker.stance();
    context.domain_start_time = tracker.domain_start_time();

    const bool pit = contacts.feet[0].surface == Surface::kPit ||
                     contacts.feet[1].surface == Surface::kPit;
    if (d->xpos[3 * pelvis + 2] < settings.fall_height || contacts.body_touches_world || pit) {
      status = RunStatus::kFell;
      failure_reason = pit ? "a foot reached the pit floor"
                           : contacts.body_touches_world ? "a body other than a foot hit the world"
                                                         : "pelvis below fall height";
      failure_time = d->time;
      break;
    }

    record = TickRecord{};
    const long allocations_before = settings.allocation_count ? settings.allocation_count() : 0;
    const auto tick_start = std::chrono::steady_clock::now();
    controller->Tick(sensed ? sensed->Sense(d) : d, context, record);
    const auto tick_end = std::chrono::steady_clock::now();
    // Read before tick_times grows: its reallocations are the loop's, not the tick's.
    if (settings.allocation_count) {
      tick_allocations += settings.allocation_count() - allocations_before;
    }
    record.tick_us = std::chrono::duration<double, std::micro>(tick_end - tick_start).count();
    tick_times.push_back(record.tick_us);
    faults.SendTorque(m, record, d, context.step);
    trace.Write(d, context, record);
    if (settings.observer) settings.observer->OnTick(d, context, record);
    faults.Check(m, d, contacts, context, record);
    ++ticks;
    const std::string qp_status = record.qp_status;
    if (qp_status == "ok") qp_times.push_back(record.qp_us);
    if (qp_status != "ok" && qp_status != "none") ++qp_failures;
    torque_clamped_ticks += record.torque_excess > 1e-6;
    max_torque_excess = std::max(max_torque_excess, record.torque_excess);
    for (size_t i = 0; i < 4; ++i) {
      if (std::isfinite(record.h[i])) h_min[i] = std::min(h_min[i], record.h[i]);
    }
    if (!context.course_done) {
      torque_norm_sum += record.ctrl.norm();
      for (int i = 0; i < m->nu; ++i) {
        const int joint = m->actuator_trnid[2 * i];
        motor_work += std::abs(record.ctrl[i] * d->qvel[m->jnt_dofadr[joint]]) * settings.control_period;
      }
      ++effort_ticks;
      walked_x = d->xpos[3 * pelvis] - start_x;
    }
    if (context.domain == Domain::kSingleSupport) {
      ++single_support_ticks;
      barrier_active_ticks += record.barriers_active > 0;
    }
    // δγ leaves 0 only when γd cannot be kept (eq. (24)); below 1e-9 is round-off.
    delta_gamma_ticks += std::isfinite(record.delta_gamma) && std::abs(record.delta_gamma) > 1e-9;
    // Scripted pushes ([[push]] in the scenario): a world-frame force at the pelvis.
    mjtNum* pelvis_force = d->xfrc_applied + 6 * pelvis;
    std::fill(pelvis_force, pelvis_force + 3, 0.0);
    for (const Push& push : scenario.pushes) {
      if (d->time >= push.t && d->time < push.t + push.duration) {
        for (int k = 0; k < 3; ++k) pelvis_force[k] += push.force[static_cast<size_t>(k)];
        char detail[96];
        std::snprintf(detail, sizeof(detail), "%.0f %.0f %.0f N for %.3f s", push.force[0],
                      push.force[1], push.force[2], push.duration);
        faults.Record("push", detail, d->time, context.step);
      }
    }
    const double tick_time = d->time;
    physics.Step(d, substeps);
    if (const FaultEvent* fault = faults.CheckStep(m, d, tick_time, context.step)) {
      end_on_fault(*fault);
      break;
    }
    if (settings.progress && d->time >= next_progress) {
      settings.progress(d->time, context.step, planned);
      next_progress += 0.25;
    }
  }
  if (context.course_done && failure_reason.empty()) status = RunStatus::kCompleted;
  trace.Close();
  WriteSteps((fs::path(dir) / "steps.csv").string(), touchdowns);

  const auto loop_end = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(loop_end - wall_start).count();
  const double loop_wall = std::chrono::duration<double>(loop_end - loop_start).count();
  int within = 0, on_stone = 0;
  for (const auto& r : touchdowns) {
    within += r.within_tolerance;
    on_stone += r.on_stone;
  }
  const auto [qp_median, qp_p99] = MedianP99(qp_times);
  nlohmann::json barrier_min = nlohmann::json::object();
  for (size_t i = 0; i < 4; ++i) {
    barrier_min["h" + std::to_string(i + 1)] =
        std::isfinite(h_min[i]) ? nlohmann::json(h_min[i]) : nlohmann::json(nullptr);
  }
  RunOutcome outcome;
  outcome.status = status;
  nlohmann::json& j = outcome.summary;
  j["status"] = ToString(status);
  j["scenario"] = scenario.name;
  j["scenario_source"] = scenario.source;
  j["seed"] = scenario.terrain.seed;
  j["controller"] = controller->name();
  j["controller_settings"] = controller->settings();
  j["reference"] = scenario.controller.reference == ReferenceKind::kLibrary ? "library"
                   : scenario.controller.reference == ReferenceKind::kGait  ? "gait"
                                                                            : "planned";
  j["barriers"] = scenario.controller.barriers;
  j["additions"] = {{"dcm_feedback", scenario.controller.dcm_feedback},
                    {"swing_placement", scenario.controller.swing_placement}};
  if (scenario.controller.reference == ReferenceKind::kLibrary) {
    j["additions"]["phase_from_entry"] = scenario.controller.phase_from_entry;
    j["additions"]["early_unload"] = scenario.controller.early_unload;
    j["additions"]["transition_blend"] = scenario.controller.transition_blend;
  }
  j["model"] = {{"mass_scale", scenario.model.mass_scale},
                {"friction", scenario.model.friction},
                {"spring_stiffness_scale", scenario.model.spring_stiffness_scale},
                {"torque_limit_scale", scenario.model.torque_limit_scale}};
  j["sensing"] = {{"latency_ticks", scenario.sensing.latency_ticks},
                  {"joint_noise", scenario.sensing.joint_noise},
                  {"imu_noise", scenario.sensing.imu_noise}};
  j["vd"] = scenario.walk.speed;
  j["steps"] = scenario.walk.steps;
  j["render"] = {{"width", scenario.render.width},
                 {"height", scenario.render.height},
                 {"fps", scenario.render.fps}};
  j["counts"] = {{"steps_planned", planned},
                 {"touchdowns", touchdowns.size()},
                 {"within_tolerance", within},
                 {"on_stone", on_stone},
                 {"ticks", ticks}};
  j["barrier_min"] = barrier_min;
  // Cost of transport: motor work over weight times distance (the pelvis's forward travel).
  const double weight = mj_getTotalmass(m) * -m->opt.gravity[2];
  j["effort"] = {{"mean_torque_norm", effort_ticks > 0 ? torque_norm_sum / effort_ticks : 0.0},
                 {"motor_work_j", motor_work},
                 {"distance_m", walked_x},
                 {"cost_of_transport", walked_x > 0.05 ? motor_work / (weight * walked_x) : 0.0}};
  j["barrier_activity"] = {
      {"single_support_ticks", single_support_ticks},
      {"active_ticks", barrier_active_ticks},
      {"active_fraction", single_support_ticks > 0 ? static_cast<double>(barrier_active_ticks) / single_support_ticks : 0.0},
      {"delta_gamma_nonzero_ticks", delta_gamma_ticks}};
  // Max-abs change of the touchdown pose [m, rad] and velocity [m/s, rad/s] from the same
  // foot's last touchdown (ReadTouchdownState): per touchdown from the third, and the
  // largest of the last ten.
  j["limit_cycle"] = {{"touchdown_pose_change", pose_change},
                      {"touchdown_velocity_change", velocity_change},
                      {"max_pose_change_last_10", MaxOfLastTen(pose_change)},
                      {"max_velocity_change_last_10", MaxOfLastTen(velocity_change)}};
  j["memory"] = {{"rss_kib_at_touchdown", rss_kib}, {"rss_kib_at_end", ResidentSetKib()}};
  j["qp"] = {{"solves", qp_times.size()},
             {"failures", qp_failures},
             {"torque_clamped_ticks", torque_clamped_ticks},
             {"max_torque_excess_nm", max_torque_excess},
             {"median_us", qp_median},
             {"p99_us", qp_p99},
             {"max_us", qp_times.empty() ? 0.0
                                         : *std::max_element(qp_times.begin(), qp_times.end())}};
  const auto [tick_median, tick_p99] = MedianP99(tick_times);
  j["control_tick"] = {
      {"median_us", tick_median},
      {"p99_us", tick_p99},
      {"max_us", tick_times.empty() ? 0.0
                                    : *std::max_element(tick_times.begin(), tick_times.end())},
      {"over_1ms", std::count_if(tick_times.begin(), tick_times.end(), [](double us) { return us > 1000.0; })},
      {"allocations_per_tick",
       settings.allocation_count && ticks > 0
           ? nlohmann::json(static_cast<double>(tick_allocations) / ticks)
           : nlohmann::json(nullptr)}};
  j["simulated_time_s"] = d->time;
  j["timings"] = {{"simulate_wall_s", wall}, {"loop_wall_s", loop_wall}};
  j["versions"] = {{"stonewalk", STONEWALK_VERSION}, {"mujoco", mj_versionString()}};
  j["failure"] = failure_reason.empty()
                     ? nlohmann::json(nullptr)
                     : nlohmann::json{{"reason", failure_reason},
                                      {"step", context.step},
                                      {"t", failure_time}};
  j["faults"] = faults.ToJson();
  WriteJson((fs::path(dir) / "run.json").string(), j);
  return outcome;
}

}  // namespace stonewalk
