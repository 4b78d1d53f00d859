#include "run_files/run_json.h"

#include <cmath>

#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk::run_files {
namespace {

using nlohmann::json;

// The keys, shared by the writer and the accessors.
constexpr const char* kStatus = "status";
constexpr const char* kScenario = "scenario";
constexpr const char* kSeed = "seed";
constexpr const char* kVd = "vd";
constexpr const char* kRender = "render";
constexpr const char* kCounts = "counts";
constexpr const char* kBarrierMin = "barrier_min";
constexpr const char* kQp = "qp";
constexpr const char* kQpFailures = "failures";
constexpr const char* kSimulatedTime = "simulated_time_s";
constexpr const char* kFailure = "failure";
constexpr const char* kFaults = "faults";
constexpr const char* kFaultEvents = "events";
constexpr const char* kTimings = "timings";
constexpr const char* kBarrierActivity = "barrier_activity";
constexpr const char* kEffort = "effort";
constexpr std::array<const char*, 4> kBarrierNames = {"h1", "h2", "h3", "h4"};

// A value of the document with its key path, for errors that name it.
class Node {
 public:
  Node(const json& value, std::string path, const std::string& file)
      : value_(value), path_(std::move(path)), file_(file) {}

  Node operator[](const std::string& key) const {
    const std::string path = path_.empty() ? key : path_ + "." + key;
    if (!value_.is_object()) Fail("must be an object");
    const auto it = value_.find(key);
    if (it == value_.end()) throw InputError(file_, 0, path, "missing key");
    return Node(*it, path, file_);
  }
  Node operator[](size_t index) const {
    return Node(value_.at(index), path_ + "[" + std::to_string(index) + "]", file_);
  }
  bool IsNull() const { return value_.is_null(); }
  size_t ArraySize() const {
    if (!value_.is_array()) Fail("must be an array");
    return value_.size();
  }
  double Number() const {
    if (!value_.is_number()) Fail("must be a number");
    return value_.get<double>();
  }
  // A number, or NaN for null (JSON has no NaN; the run writes null instead).
  double NumberOrNull() const { return IsNull() ? NAN : Number(); }
  std::int64_t Whole() const {
    if (!value_.is_number_integer()) Fail("must be an integer");
    return value_.get<std::int64_t>();
  }
  int Integer() const { return static_cast<int>(Whole()); }
  std::string String() const {
    if (!value_.is_string()) Fail("must be a string");
    return value_.get<std::string>();
  }
  const json& value() const { return value_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void Fail(const std::string& what) const { throw InputError(file_, 0, path_, what); }

 private:
  const json& value_;
  std::string path_;
  const std::string& file_;
};

void AddTimings(const Node& node, const std::string& prefix,
                std::vector<std::pair<std::string, double>>& out) {
  if (!node.value().is_object()) node.Fail("must be an object");
  for (const auto& item : node.value().items()) {
    const Node value = node[item.key()];
    const std::string name = prefix.empty() ? item.key() : prefix + "." + item.key();
    if (value.value().is_object()) {
      AddTimings(value, name, out);
    } else {
      out.emplace_back(name, value.Number());
    }
  }
}

}  // namespace

void SetRunJsonFields(const RunJsonFields& fields, json& run) {
  run[kStatus] = fields.status;
  run[kScenario] = fields.scenario;
  run[kSeed] = fields.seed;
  run[kVd] = fields.vd;
  run[kRender] = {
      {"width", fields.render.width}, {"height", fields.render.height}, {"fps", fields.render.fps}};
  const RunCounts& counts = fields.counts;
  run[kCounts] = {{"steps_planned", counts.steps_planned},
                  {"touchdowns", counts.touchdowns},
                  {"within_tolerance", counts.within_tolerance},
                  {"on_stone", counts.on_stone},
                  {"ticks", counts.ticks}};
  json barrier_min = json::object();
  for (size_t i = 0; i < kBarrierNames.size(); ++i) {
    const double h = fields.barrier_min[i];
    barrier_min[kBarrierNames[i]] = std::isfinite(h) ? json(h) : json(nullptr);
  }
  run[kBarrierMin] = barrier_min;
  run[kQp][kQpFailures] = fields.qp_failures;
  run[kSimulatedTime] = fields.simulated_time_s;
  run[kFailure] = fields.failure ? json{{"reason", fields.failure->reason},
                                        {"step", fields.failure->step},
                                        {"t", fields.failure->t}}
                                 : json(nullptr);
  json timings = json::object();
  for (const auto& [name, seconds] : fields.timings) timings[name] = seconds;
  run[kTimings] = timings;
}

RunJson::RunJson(json document, std::string file)
    : document_(std::move(document)), file_(std::move(file)) {
  if (!document_.is_object()) throw InputError(file_, 0, "", "expected a JSON object");
}

RunJson RunJson::Read(const std::string& path) { return RunJson(ReadJson(path), path); }

std::string RunJson::status() const { return Node(document_, "", file_)[kStatus].String(); }

std::string RunJson::scenario() const { return Node(document_, "", file_)[kScenario].String(); }

std::int64_t RunJson::seed() const { return Node(document_, "", file_)[kSeed].Whole(); }

double RunJson::vd() const { return Node(document_, "", file_)[kVd].Number(); }

VideoFormat RunJson::render() const {
  const Node render = Node(document_, "", file_)[kRender];
  return {render["width"].Integer(), render["height"].Integer(), render["fps"].Number()};
}

RunCounts RunJson::counts() const {
  const Node counts = Node(document_, "", file_)[kCounts];
  RunCounts out;
  out.steps_planned = counts["steps_planned"].Integer();
  out.touchdowns = counts["touchdowns"].Integer();
  out.within_tolerance = counts["within_tolerance"].Integer();
  out.on_stone = counts["on_stone"].Integer();
  out.ticks = counts["ticks"].Integer();
  return out;
}

std::array<double, 4> RunJson::barrier_min() const {
  const Node minima = Node(document_, "", file_)[kBarrierMin];
  std::array<double, 4> out{};
  for (size_t i = 0; i < kBarrierNames.size(); ++i) {
    out[i] = minima[kBarrierNames[i]].NumberOrNull();
  }
  return out;
}

int RunJson::qp_failures() const { return Node(document_, "", file_)[kQp][kQpFailures].Integer(); }

double RunJson::simulated_time_s() const {
  return Node(document_, "", file_)[kSimulatedTime].Number();
}

BarrierActivity RunJson::barrier_activity() const {
  const Node activity = Node(document_, "", file_)[kBarrierActivity];
  return {activity["single_support_ticks"].Integer(), activity["active_ticks"].Integer()};
}

RunEffort RunJson::effort() const {
  const Node effort = Node(document_, "", file_)[kEffort];
  return {effort["mean_torque_norm"].Number(), effort["cost_of_transport"].Number()};
}

std::optional<RunFailure> RunJson::failure() const {
  const Node failure = Node(document_, "", file_)[kFailure];
  if (failure.IsNull()) return std::nullopt;
  return RunFailure{failure["reason"].String(), failure["step"].Integer(),
                    failure["t"].NumberOrNull()};
}

std::vector<FaultRecord> RunJson::fault_events() const {
  const Node events = Node(document_, "", file_)[kFaults][kFaultEvents];
  std::vector<FaultRecord> out;
  for (size_t i = 0; i < events.ArraySize(); ++i) {
    const Node event = events[i];
    out.push_back({event["kind"].String(), event["step"].Integer(), event["t"].NumberOrNull()});
  }
  return out;
}

std::vector<std::pair<std::string, double>> RunJson::timings() const {
  std::vector<std::pair<std::string, double>> out;
  AddTimings(Node(document_, "", file_)[kTimings], "", out);
  return out;
}

}  // namespace stonewalk::run_files
