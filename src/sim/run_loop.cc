#include "sim/run_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/json_file.h"
#include "model/model.h"
#include "model/scene.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/stones_json.h"
#include "run_files/timing_csv.h"
#include "run_files/trace_csv.h"
#include "sim/contact_monitor.h"
#include "sim/disturbances.h"
#include "sim/fault_monitor.h"
#include "sim/hybrid_tracker.h"
#include "sim/physics_tick.h"
#include "sim/tick_statistics.h"
#include "sim/touchdown_log.h"
#include "sim/world_mismatch.h"
#include "terrain/course_mesh_export.h"
#include "terrain/polygon.h"
#include "terrain/stones_mjcf.h"

namespace stonewalk {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kStandKeyframe = "stand";

Foot ToCourseFoot(Foot f) { return f == Foot::kLeft ? Foot::kLeft : Foot::kRight; }

double Seconds(Clock::duration duration) { return std::chrono::duration<double>(duration).count(); }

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

// Writes scene.xml (the exact scene that is simulated), stones.json and course.glb into
// `dir`, and loads the scene.
ModelPtr WriteCourseFiles(const std::string& robot_xml, const terrain::Course& course,
                          const std::string& dir) {
  const terrain::MjcfFragments stones = terrain::StonesToMjcf(course);
  const std::string scene_path = run_files::RunFilePath(dir, run_files::kSceneXml);
  {
    std::ofstream(scene_path, std::ios::binary)
        << ComposeSceneXml(robot_xml, stones.assets, stones.worldbody, false);
  }
  run_files::WriteStonesJson(run_files::RunFilePath(dir, run_files::kStonesJson), course);
  terrain::ExportCourseGlb(course, run_files::RunFilePath(dir, run_files::kCourseGlb));
  return LoadModel(scene_path);
}

// [model]: when the simulated robot differs, the controller's model is the scene loaded
// apart, and `world` gets the mismatch; null (the world's model serves both) otherwise.
ModelPtr ControllerModelApart(const Scenario& scenario, const std::string& dir, mjModel* world) {
  if (scenario.model.nominal()) return nullptr;
  ModelPtr controller_model = LoadModel(run_files::RunFilePath(dir, run_files::kSceneXml));
  ApplyModelMismatch(scenario.model, scenario.source, world);
  return controller_model;
}

// The robot standing in its `stand` keyframe, with its kinematics computed.
DataPtr StandingData(const mjModel* m, const std::string& robot_xml) {
  DataPtr data(mj_makeData(m));
  const int key = mj_name2id(m, mjOBJ_KEY, kStandKeyframe);
  if (key < 0) throw InputError(robot_xml, 0, "keyframe", "no keyframe 'stand'");
  mj_resetDataKeyframe(m, data.get(), key);
  mj_forward(m, data.get());
  return data;
}

// The scenario's choices as run.json records them (controller, model, sensing, steps).
nlohmann::json ScenarioChoicesJson(const Scenario& scenario) {
  const ControllerChoice& controller = scenario.controller;
  nlohmann::json j;
  j["scenario_source"] = scenario.source;
  j["reference"] = ToString(controller.reference);
  j["barriers"] = controller.barriers;
  j["additions"] = {{"dcm_feedback", controller.dcm_feedback},
                    {"swing_placement", controller.swing_placement}};
  if (controller.reference == ReferenceKind::kLibrary) {
    j["additions"]["phase_from_entry"] = controller.phase_from_entry;
    j["additions"]["early_unload"] = controller.early_unload;
    j["additions"]["transition_blend"] = controller.transition_blend;
    j["additions"]["monotone_phase"] = controller.monotone_phase;
    j["additions"]["step_preview"] = controller.step_preview;
  }
  j["model"] = {{"mass_scale", scenario.model.mass_scale},
                {"friction", scenario.model.friction},
                {"spring_stiffness_scale", scenario.model.spring_stiffness_scale},
                {"torque_limit_scale", scenario.model.torque_limit_scale}};
  j["sensing"] = {{"latency_ticks", scenario.sensing.latency_ticks},
                  {"joint_noise", scenario.sensing.joint_noise},
                  {"imu_noise", scenario.sensing.imu_noise}};
  j["steps"] = scenario.walk.steps;
  return j;
}

// One run: the constructor sets it up (course, run files, model, controller), Run
// simulates it tick by tick and writes the summary.
class RunSimulation {
 public:
  RunSimulation(const Scenario& scenario, const RunSettings& settings,
                const ControllerFactory& make_controller, const std::string& dir);
  RunOutcome Run();

 private:
  const mjModel* controller_model() const {
    return controller_model_ ? controller_model_.get() : m_;
  }
  Eigen::Vector2d SoleXy(Foot foot) const {
    const mjtNum* p = d_->site_xpos + 3 * sole_site_[static_cast<size_t>(foot)];
    return Eigen::Vector2d(p[0], p[1]);
  }
  void AimAt(int step);
  bool Tick();
  bool Touchdown(const ContactSummary& contacts);
  bool Fell(const ContactSummary& contacts);
  void ControlTick(const ContactSummary& contacts);
  void WriteTraceRow();
  bool End(RunStatus status, const std::string& reason);
  bool EndOnFault(const FaultEvent& fault);
  nlohmann::json Summary(double simulate_wall_s, double loop_wall_s) const;

  const Scenario& scenario_;
  const RunSettings& settings_;
  const std::string dir_;
  const Clock::time_point wall_start_;
  const terrain::Course course_;
  ModelPtr model_;  // the simulated world
  ModelPtr controller_model_;
  const mjModel* m_;
  DataPtr data_;
  mjData* d_;
  const std::array<int, 2> sole_site_;
  const int pelvis_;
  std::unique_ptr<Controller> controller_;
  std::optional<SensedState> sensed_;  // [sensing]: a delayed, noisy state
  PhysicsTick physics_;
  ContactMonitor monitor_;
  FaultMonitor faults_;
  Disturbances disturbances_;
  HybridTracker tracker_;
  run_files::TraceCsvWriter trace_;
  run_files::TimingCsvWriter timing_;
  const int planned_;   // steps (stones) on the course
  const int substeps_;  // physics steps per control tick
  const double time_limit_;
  const double start_x_;  // the pelvis's at the start [m]
  StepContext context_;
  double end_time_ = std::numeric_limits<double>::infinity();  // once every stone is done
  double next_progress_ = 0.0;
  RunStatus status_ = RunStatus::kTimeout;
  std::string failure_reason_;
  double failure_time_ = kNotApplicable;
  TouchdownLog touchdowns_;
  TickStatistics ticks_;
  TickRecord record_;
};

RunSimulation::RunSimulation(const Scenario& scenario, const RunSettings& settings,
                             const ControllerFactory& make_controller, const std::string& dir)
    : scenario_(scenario),
      settings_(settings),
      dir_(dir),
      wall_start_(Clock::now()),
      course_(terrain::GenerateCourse(CourseSpecFor(scenario))),
      model_(WriteCourseFiles(settings.robot_xml, course_, dir)),
      controller_model_(ControllerModelApart(scenario, dir, model_.get())),
      m_(model_.get()),
      data_(StandingData(m_, settings.robot_xml)),
      d_(data_.get()),
      sole_site_{mj_name2id(m_, mjOBJ_SITE, "left_sole"), mj_name2id(m_, mjOBJ_SITE, "right_sole")},
      pelvis_(mj_name2id(m_, mjOBJ_BODY, "pelvis")),
      controller_(make_controller(controller_model(), course_)),
      physics_(m_),
      monitor_(m_),
      faults_(m_),
      disturbances_(m_, scenario),
      // Step 0 is made by the foot of stone 0; the other foot stands.
      tracker_(Other(course_.stones.front().foot), HybridTrackerSettings{}),
      trace_(run_files::RunFilePath(dir, run_files::kTraceCsv), {m_->nq, m_->nv, m_->nu}),
      timing_(run_files::RunFilePath(dir, run_files::kTimingCsv)),
      planned_(static_cast<int>(course_.stones.size())),
      substeps_(
          std::max(1, static_cast<int>(std::lround(settings.control_period / m_->opt.timestep)))),
      time_limit_(settings.initial_time_budget + settings.time_per_step * planned_),
      start_x_(d_->xpos[3 * pelvis_]) {
  if (!scenario.sensing.exact()) {
    sensed_.emplace(controller_model(), scenario.sensing, scenario.terrain.seed);
  }
  context_.stance = tracker_.stance();
  context_.tolerance = course_.spec.tolerance;
  context_.walk_speed = scenario.walk.speed;
  AimAt(0);
  context_.stance_sole = SoleXy(context_.stance);
}

void RunSimulation::AimAt(int step) {
  const size_t i = static_cast<size_t>(step);
  context_.target = course_.stones[i].target;
  context_.has_next_target = i + 1 < course_.stones.size();
  if (context_.has_next_target) context_.next_target = course_.stones[i + 1].target;
}

RunOutcome RunSimulation::Run() {
  if (settings_.observer) settings_.observer->OnStart(m_);
  const Clock::time_point loop_start = Clock::now();
  while (d_->time < std::min(time_limit_, end_time_)) {
    if (settings_.interrupted && settings_.interrupted()) break;
    if (!Tick()) break;
  }
  if (context_.course_done && failure_reason_.empty()) status_ = RunStatus::kCompleted;
  trace_.Close();
  timing_.Close();
  run_files::WriteStepsCsv(run_files::RunFilePath(dir_, run_files::kStepsCsv), touchdowns_.rows());

  const Clock::time_point loop_end = Clock::now();
  RunOutcome outcome;
  outcome.status = status_;
  outcome.summary = Summary(Seconds(loop_end - wall_start_), Seconds(loop_end - loop_start));
  WriteJson(run_files::RunFilePath(dir_, run_files::kRunJson), outcome.summary);
  return outcome;
}

// One control tick; false when the run ends in it.
bool RunSimulation::Tick() {
  // mj_step leaves M, the Jacobians and the contact forces one physics step older than
  // qpos/qvel; recompute them so contact tracking and the controller see one state
  // (physics.Step reuses what does not depend on the new ctrl). A non-finite state is
  // caught before Forward's state checks would reset it silently; CheckStep reports
  // such a reset too.
  disturbances_.InjectDue(d_, faults_, context_.step);
  if (const FaultEvent* fault = faults_.CheckState(m_, d_, context_.step)) {
    return EndOnFault(*fault);
  }
  const double read_time = d_->time;
  physics_.Forward(d_);
  if (const FaultEvent* fault = faults_.CheckStep(m_, d_, read_time, context_.step)) {
    return EndOnFault(*fault);
  }
  const ContactSummary contacts = monitor_.Read(m_, d_);
  const HybridEvent event = tracker_.Update(d_->time, contacts);
  if (event == HybridEvent::kTouchdown && !context_.course_done && !Touchdown(contacts)) {
    return false;
  }
  context_.domain = tracker_.domain();
  context_.stance = tracker_.stance();
  context_.domain_start_time = tracker_.domain_start_time();
  if (Fell(contacts)) return false;

  ControlTick(contacts);
  disturbances_.ApplyPushes(d_, faults_, context_.step);
  const double tick_time = d_->time;
  physics_.Step(d_, substeps_);
  if (const FaultEvent* fault = faults_.CheckStep(m_, d_, tick_time, context_.step)) {
    return EndOnFault(*fault);
  }
  if (settings_.progress && d_->time >= next_progress_) {
    settings_.progress(d_->time, context_.step, planned_);
    next_progress_ += 0.25;
  }
  return true;
}

// The touchdown of the foot that just landed: its steps.csv row, and the next step's
// target. False when it missed its stone (which ends the run).
bool RunSimulation::Touchdown(const ContactSummary& contacts) {
  const Foot foot = tracker_.stance();
  const int site = sole_site_[static_cast<size_t>(foot)];
  const terrain::Stone& stone = course_.stones[static_cast<size_t>(context_.step)];
  const Eigen::Vector2d sole = SoleXy(foot);
  const FootContact& contact = contacts.feet[static_cast<size_t>(foot)];
  run_files::StepRow row;
  row.step = context_.step;
  row.foot = ToCourseFoot(foot);
  row.t = d_->time;
  row.target_length = stone.target_length;
  row.target_width = stone.target_width;
  row.length = sole.x() - context_.stance_sole.x();
  row.width = std::abs(sole.y() - context_.stance_sole.y());
  row.length_error = sole.x() - stone.target.x();
  row.width_error = sole.y() - stone.target.y();
  row.within_tolerance = std::abs(row.length_error) <= stone.tolerance + 1e-9 &&
                         std::abs(row.width_error) <= stone.tolerance + 1e-9;
  row.on_stone = contact.surface == Surface::kStone && row.foot == stone.foot &&
                 SoleOnPolygon(d_, site, course_.spec, stone.support_polygon);
  touchdowns_.Add(row, ReadTouchdownState(m_, d_, pelvis_, site));
  if (settings_.observer) settings_.observer->OnTouchdown(row);
  if (!row.on_stone) {
    return End(RunStatus::kMissedStone,
               "touchdown of step " + std::to_string(row.step) + " not on its stone");
  }
  context_.stance_sole = sole;
  ++context_.step;
  if (context_.step == planned_) {
    context_.course_done = true;
    end_time_ = d_->time + settings_.settle_time;
  } else {
    AimAt(context_.step);
  }
  return true;
}

// True (and the run ends) when the pelvis is below the fall height, a body other than a
// foot touches the world or a foot reached the pit floor.
bool RunSimulation::Fell(const ContactSummary& contacts) {
  const bool pit =
      contacts.feet[0].surface == Surface::kPit || contacts.feet[1].surface == Surface::kPit;
  const bool low = d_->xpos[3 * pelvis_ + 2] < settings_.fall_height;
  if (!low && !contacts.body_touches_world && !pit) return false;
  End(RunStatus::kFell, pit                           ? "a foot reached the pit floor"
                        : contacts.body_touches_world ? "a body other than a foot hit the world"
                                                      : "pelvis below fall height");
  return true;
}

// The controller's tick, its torque sent, its trace row and its statistics.
void RunSimulation::ControlTick(const ContactSummary& contacts) {
  record_ = TickRecord{};
  const long allocations_before = settings_.allocation_count ? settings_.allocation_count() : 0;
  const Clock::time_point tick_start = Clock::now();
  controller_->Tick(sensed_ ? sensed_->Sense(d_) : d_, context_, record_);
  const Clock::time_point tick_end = Clock::now();
  // Read before the statistics grow: their reallocations are the loop's, not the tick's.
  const long allocations =
      settings_.allocation_count ? settings_.allocation_count() - allocations_before : 0;
  record_.tick_us = std::chrono::duration<double, std::micro>(tick_end - tick_start).count();
  ticks_.AddTickTime(record_.tick_us, allocations);
  faults_.SendTorque(m_, record_, d_, context_.step);
  WriteTraceRow();
  if (settings_.observer) settings_.observer->OnTick(d_, context_, record_);
  faults_.Check(m_, d_, contacts, context_, record_);
  ticks_.Add(m_, d_, context_, record_, settings_.control_period, d_->xpos[3 * pelvis_] - start_x_);
}

void RunSimulation::WriteTraceRow() {
  run_files::TraceRow row;
  row.t = d_->time;
  row.domain = ToString(context_.domain);
  row.stance = ToString(context_.stance);
  row.tau = record_.tau;
  row.qpos = d_->qpos;
  row.qvel = d_->qvel;
  row.ctrl = d_->ctrl;  // the torque sent, after SendTorque's checks
  row.h = record_.h;
  row.B = record_.B;
  row.V = record_.V;
  row.delta = record_.delta;
  row.delta_gamma = record_.delta_gamma;
  row.qp_status = record_.qp_status;
  trace_.Write(row);
  timing_.Write({d_->time, record_.qp_status, record_.qp_us, record_.tick_us});
}

bool RunSimulation::End(RunStatus status, const std::string& reason) {
  status_ = status;
  failure_reason_ = reason;
  failure_time_ = d_->time;
  return false;
}

// A non-finite state ends the run (status fell) with the fault as its failure; the run's
// time is the fault's (a MuJoCo reset would have put it back to 0).
bool RunSimulation::EndOnFault(const FaultEvent& fault) {
  status_ = RunStatus::kFell;
  failure_reason_ = fault.kind + ": " + fault.detail;
  failure_time_ = fault.t;
  d_->time = fault.t;
  return false;
}

nlohmann::json RunSimulation::Summary(double simulate_wall_s, double loop_wall_s) const {
  nlohmann::json j = ScenarioChoicesJson(scenario_);
  j["controller"] = controller_->name();
  j["controller_settings"] = controller_->settings();
  j["barrier_activity"] = ticks_.BarrierActivityJson();
  j["effort"] = ticks_.EffortJson(mj_getTotalmass(m_) * -m_->opt.gravity[2]);
  j["limit_cycle"] = touchdowns_.LimitCycleJson();
  j["memory"] = touchdowns_.MemoryJson();
  j["qp"] = ticks_.QpJson();
  j["control_tick"] = ticks_.ControlTickJson(static_cast<bool>(settings_.allocation_count));
  j["versions"] = {{"stonewalk", STONEWALK_VERSION}, {"mujoco", mj_versionString()}};
  j["faults"] = faults_.ToJson();

  run_files::RunJsonFields fields;
  fields.status = ToString(status_);
  fields.scenario = scenario_.name;
  fields.seed = scenario_.terrain.seed;
  fields.vd = scenario_.walk.speed;
  fields.render = {scenario_.render.width, scenario_.render.height, scenario_.render.fps};
  fields.counts = {planned_, static_cast<int>(touchdowns_.rows().size()),
                   touchdowns_.within_tolerance(), touchdowns_.on_stone(), ticks_.ticks()};
  fields.barrier_min = ticks_.barrier_min();  // infinite (written null) where never active
  fields.qp_failures = ticks_.qp_failures();
  fields.simulated_time_s = d_->time;
  if (!failure_reason_.empty()) {
    fields.failure = run_files::RunFailure{failure_reason_, context_.step, failure_time_};
  }
  fields.timings = {{"simulate_wall_s", simulate_wall_s}, {"loop_wall_s", loop_wall_s}};
  run_files::SetRunJsonFields(fields, j);
  return j;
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
  if (!std::filesystem::exists(settings.robot_xml)) {
    throw InputError(settings.robot_xml, 0, "model", "model file not found");
  }
  RunSimulation run(scenario, settings, make_controller, dir);
  return run.Run();
}

}  // namespace stonewalk
