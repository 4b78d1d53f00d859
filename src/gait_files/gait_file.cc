#include "gait_files/gait_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "control/bezier.h"
#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

constexpr int kBezierColumns = 8;  // 7th order

// The controller's row names, in OutputRow order (the gait file's names).
constexpr std::array<const char*, kOutputRowCount> kRowNames = {
    "stance_knee_pitch", "stance_torso_pitch", "stance_ankle_roll", "stance_torso_roll",
    "stance_hip_yaw",    "waist_roll",         "waist_pitch",       "waist_yaw",
    "swing_knee_pitch",  "swing_slope",        "swing_leg_roll",    "swing_foot_roll",
    "swing_foot_pitch",  "swing_foot_yaw"};

// A JSON node and its dotted key, so every error names where it is.
class Node {
 public:
  Node(const nlohmann::json& j, std::string key, const std::string& file)
      : j_(j), key_(std::move(key)), file_(file) {}

  Node operator[](const char* name) const {
    if (!j_.is_object()) Fail("expected an object");
    const auto it = j_.find(name);
    const std::string key = key_.empty() ? name : key_ + "." + name;
    if (it == j_.end()) throw InputError(file_, 0, key, "missing");
    return Node(*it, key, file_);
  }
  Node operator[](size_t i) const {
    return Node(j_.at(i), key_ + "[" + std::to_string(i) + "]", file_);
  }
  size_t ArraySize(size_t expected = 0) const {
    if (!j_.is_array() || j_.empty()) Fail("expected a non-empty array");
    if (expected > 0 && j_.size() != expected) {
      Fail("expected " + std::to_string(expected) + " entries, found " + std::to_string(j_.size()));
    }
    return j_.size();
  }
  double Number() const {
    if (!j_.is_number() || !std::isfinite(j_.get<double>())) Fail("expected a finite number");
    return j_.get<double>();
  }
  std::string String() const {
    if (!j_.is_string()) Fail("expected a string");
    return j_.get<std::string>();
  }
  Eigen::VectorXd Vector(size_t size) const {
    ArraySize(size);
    Eigen::VectorXd v(static_cast<Eigen::Index>(size));
    for (size_t i = 0; i < size; ++i) v(static_cast<Eigen::Index>(i)) = (*this)[i].Number();
    return v;
  }
  [[noreturn]] void Fail(const std::string& what) const { throw InputError(file_, 0, key_, what); }

 private:
  const nlohmann::json& j_;
  std::string key_;
  const std::string& file_;
};

void ReadDomain(const Node& d, Domain domain, int nq, int nv, DomainReference* ref,
                GaitNodes* nodes) {
  const int rows = OutputCount(domain);
  const Node outputs = d["outputs"];
  outputs.ArraySize(static_cast<size_t>(rows));
  for (int i = 0; i < rows; ++i) {
    if (outputs[static_cast<size_t>(i)].String() != kRowNames[static_cast<size_t>(i)]) {
      outputs[static_cast<size_t>(i)].Fail(std::string("expected ") +
                                           kRowNames[static_cast<size_t>(i)] +
                                           " (the controller's output order)");
    }
  }
  const Node alpha = d["alpha"];
  alpha.ArraySize(static_cast<size_t>(rows));
  ref->alpha.resize(rows, kBezierColumns);
  for (int i = 0; i < rows; ++i) {
    ref->alpha.row(i) = alpha[static_cast<size_t>(i)].Vector(kBezierColumns).transpose();
  }
  ref->hip_start = d["hip_position"]["start"].Number();
  ref->hip_end = d["hip_position"]["end"].Number();
  if (!(ref->hip_end > ref->hip_start))
    d["hip_position"].Fail("expected start < end (δp_hip advances)");
  ref->duration = d["duration"].Number();
  if (!(ref->duration > 0.0)) d["duration"].Fail("expected a positive duration");

  const Node n = d["nodes"];
  const size_t count = n["t"].ArraySize();
  n["qpos"].ArraySize(count);
  n["qvel"].ArraySize(count);
  n["wrench"].ArraySize(count);
  nodes->t.clear();
  nodes->qpos.clear();
  nodes->qvel.clear();
  nodes->wrench.clear();
  const size_t wrench = domain == Domain::kDoubleSupport ? 12 : 6;
  for (size_t k = 0; k < count; ++k) {
    nodes->t.push_back(n["t"][k].Number());
    nodes->qpos.push_back(n["qpos"][k].Vector(static_cast<size_t>(nq)));
    nodes->qvel.push_back(n["qvel"][k].Vector(static_cast<size_t>(nv)));
    nodes->wrench.push_back(n["wrench"][k].Vector(wrench));
  }
}

}  // namespace

void ScaleSwingFootRows(const SoleSize& sole, Eigen::MatrixXd* alpha) {
  alpha->row(kSwingFootRoll) /= 2.0 * sole.half_width;
  alpha->row(kSwingFootPitch) /= 2.0 * sole.half_length;
  alpha->row(kSwingFootYaw) /= 2.0 * sole.half_length;
}

GaitFile ReadGaitFile(const std::string& path, const SoleSize& sole, int nq, int nv) {
  return ParseGait(ReadJson(path), path, "", sole, nq, nv);
}

GaitFile ParseGait(const nlohmann::json& j, const std::string& path, const std::string& key,
                   const SoleSize& sole, int nq, int nv) {
  if (!(sole.half_length > 0.0 && sole.half_width > 0.0)) {
    throw std::invalid_argument("ParseGait: sole size must be positive");
  }
  const Node root(j, key, path);
  if (root["format"].String() != "stonewalk-gait-1")
    root["format"].Fail("expected stonewalk-gait-1");
  if (root["bezier_order"].Number() != 7.0) root["bezier_order"].Fail("expected 7");
  if (root["stance"].String() != "left") root["stance"].Fail("expected left");

  GaitFile gait;
  gait.reference.phase = PhaseSource::kHipPosition;
  gait.reference.vd = root["vd"].Number();
  const Node legs = root["leg_geometry"];
  gait.legs.ankle = legs["ankle"].Number();
  gait.legs.calf = legs["calf"].Number();
  gait.legs.thigh = legs["thigh"].Number();
  if (!(gait.legs.ankle > 0 && gait.legs.calf > 0 && gait.legs.thigh > 0)) {
    legs.Fail("expected positive lengths");
  }
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const size_t i = static_cast<size_t>(domain);
    ReadDomain(root["domains"][domain == Domain::kDoubleSupport ? "ds" : "ss"], domain, nq, nv,
               &gait.reference.domains[i], &gait.nodes[i]);
  }
  ScaleSwingFootRows(sole,
                     &gait.reference.domains[static_cast<size_t>(Domain::kSingleSupport)].alpha);
  gait.step_length = root["achieved"]["step_length"].Number();
  gait.step_width = root["achieved"]["step_width"].Number();
  gait.step_time = root["step_time"].Number();
  gait.fixed_point_qpos = root["fixed_point"]["qpos"].Vector(static_cast<size_t>(nq));
  gait.fixed_point_qvel = root["fixed_point"]["qvel"].Vector(static_cast<size_t>(nv));
  try {
    ValidateGaitReference(gait.reference);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, key.empty() ? "domains" : key + ".domains", e.what());
  }
  return gait;
}

void FitHipVelocity(const JointMap& map, GaitFile* gait) {
  const LegLengths& legs = gait->legs;
  const auto hip = [&](const Eigen::VectorXd& v, bool velocity) {
    const auto at = [&](LegJoint j) {
      const Joint joint = LegJointOf(Foot::kLeft, j);
      return v(velocity ? map.dof[joint] : map.qpos[joint]);
    };
    return LinearHipPosition(legs, at(kAnklePitch), at(kKneePitch), at(kHipPitch));
  };
  for (size_t i = 0; i < gait->nodes.size(); ++i) {
    const GaitNodes& nodes = gait->nodes[i];
    DomainReference& ref = gait->reference.domains[i];
    const int n = static_cast<int>(nodes.t.size());
    Eigen::VectorXd tau(n);
    Eigen::MatrixXd rate(1, n);
    for (int k = 0; k < n; ++k) {
      tau(k) = (hip(nodes.qpos[static_cast<size_t>(k)], false) - ref.hip_start) /
               (ref.hip_end - ref.hip_start);
      rate(0, k) = hip(nodes.qvel[static_cast<size_t>(k)], true);
    }
    BezierFitter fitter(tau, kBezierColumns - 1, 1);
    Eigen::MatrixXd coefficients;
    fitter.Fit(rate, &coefficients);
    ref.hip_velocity = coefficients.row(0);
  }
}

namespace {

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json ToJson(const std::vector<Eigen::VectorXd>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::VectorXd& row : rows) out.push_back(ToJson(row));
  return out;
}

nlohmann::json DomainJson(const GaitDomainRecord& d) {
  nlohmann::json out = {{"duration", d.duration},
                        {"outputs", d.outputs},
                        {"alpha", ToJson(d.alpha)},
                        {"hip_position", {{"start", d.hip_start}, {"end", d.hip_end}}},
                        {"nodes",
                         {{"t", d.t},
                          {"qpos", ToJson(d.qpos)},
                          {"qvel", ToJson(d.qvel)},
                          {"ctrl", ToJson(d.ctrl)},
                          {"wrench", ToJson(d.wrench)}}}};
  if (!d.swing_spring_stop_force.empty()) {
    out["nodes"]["swing_spring_stop_force"] = d.swing_spring_stop_force;
  }
  return out;
}

}  // namespace

nlohmann::json GaitFileJson(const GaitRecord& gait) {
  nlohmann::json domains;
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    domains[ToString(domain)] = DomainJson(gait.domains[static_cast<size_t>(domain)]);
  }
  return {
      {"format", "stonewalk-gait-1"},
      {"stance", "left"},
      {"description",
       "One step with the left foot as stance (sole at the origin), ds then ss; mirror for right "
       "stance. Outputs and phase: src/gait/gait_outputs.h. qpos/qvel are MuJoCo coordinates."},
      {"vd", gait.vd},
      {"bezier_order", kBezierColumns - 1},
      {"leg_geometry",
       {{"ankle", gait.legs.ankle}, {"calf", gait.legs.calf}, {"thigh", gait.legs.thigh}}},
      {"step_time", gait.step_time},
      {"domains", domains},
      {"fixed_point",
       {{"qpos", ToJson(gait.fixed_point_qpos)}, {"qvel", ToJson(gait.fixed_point_qvel)}}},
      {"pre_impact",
       {{"qpos", ToJson(gait.pre_impact_qpos)}, {"qvel", ToJson(gait.pre_impact_qvel)}}},
      {"post_impact_qvel", ToJson(gait.post_impact_qvel)},
      {"impact_impulse", ToJson(gait.impact_impulse)},
      {"achieved",
       {{"step_length", gait.step_length},
        {"step_width", gait.step_width},
        {"speed", gait.speed},
        {"cost_of_transport", gait.cost_of_transport},
        {"max_abs_torque", gait.max_abs_torque}}},
      {"optimizer", {{"settings", gait.optimizer_settings}}}};
}

std::string DefaultGaitPath() { return STONEWALK_SOURCE_DIR "/models/durus/gait_nominal.json"; }

}  // namespace stonewalk
