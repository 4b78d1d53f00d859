// run.json: the fields the readers need read back exactly as the run sets them, beside the
// run's other keys, and a missing or mistyped one names the file and the key path.
#include "run_files/run_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "core/error.h"
#include "core/json_file.h"
#include "support/scratch.h"

namespace stonewalk::run_files {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

RunJsonFields Fields() {
  RunJsonFields fields;
  fields.status = "fell";
  fields.scenario = "case2";
  fields.seed = 1007;
  fields.vd = 0.6;
  fields.render = {640, 360, 25.0};
  fields.counts = {30, 12, 11, 12, 7345};
  fields.barrier_min = {0.004, -0.0015, NAN, 0.0};
  fields.qp_failures = 2;
  fields.simulated_time_s = 7.345;
  fields.failure = RunFailure{"pelvis below fall height", 12, 7.344};
  fields.timings = {{"simulate_wall_s", 3.5}, {"loop_wall_s", 3.25}};
  return fields;
}

json Document() {
  json run = {{"controller", "clf_ecbf_qp"}, {"qp", {{"solves", 7000}}}};
  SetRunJsonFields(Fields(), run);
  run["faults"] = {{"events",
                    {{{"kind", "push"}, {"t", 1.25}, {"step", 3}, {"detail", "0 60 0 N"}},
                     {{"kind", "qp_failure"}, {"t", 7.0}, {"step", 12}, {"detail", "x"}}}}};
  return run;
}

std::string KeyOfError(const std::function<void(const RunJson&)>& read, const json& document) {
  try {
    read(RunJson(document, "dir/run.json"));
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "dir/run.json");
    return error.key();
  }
  return "(accepted)";
}

TEST(RunJson, RoundTripIsExact) {
  const fs::path dir = test::FreshScratchDir("run_files_run_json");
  const std::string path = (dir / "run.json").string();
  WriteJson(path, Document());
  const RunJson run = RunJson::Read(path);
  const RunJsonFields fields = Fields();
  EXPECT_EQ(run.status(), fields.status);
  EXPECT_EQ(run.scenario(), fields.scenario);
  EXPECT_EQ(run.seed(), 1007);
  EXPECT_EQ(run.vd(), fields.vd);
  EXPECT_EQ(run.render().width, 640);
  EXPECT_EQ(run.render().height, 360);
  EXPECT_EQ(run.render().fps, 25.0);
  const RunCounts counts = run.counts();
  EXPECT_EQ(counts.steps_planned, 30);
  EXPECT_EQ(counts.touchdowns, 12);
  EXPECT_EQ(counts.within_tolerance, 11);
  EXPECT_EQ(counts.on_stone, 12);
  EXPECT_EQ(counts.ticks, 7345);
  const std::array<double, 4> minima = run.barrier_min();
  EXPECT_EQ(minima[0], 0.004);
  EXPECT_EQ(minima[1], -0.0015);
  EXPECT_TRUE(std::isnan(minima[2]));  // never active: null in the file
  EXPECT_EQ(minima[3], 0.0);
  EXPECT_EQ(run.qp_failures(), 2);
  EXPECT_EQ(run.simulated_time_s(), 7.345);
  ASSERT_TRUE(run.failure().has_value());
  EXPECT_EQ(run.failure()->reason, "pelvis below fall height");
  EXPECT_EQ(run.failure()->step, 12);
  EXPECT_EQ(run.failure()->t, 7.344);
  const std::vector<FaultRecord> events = run.fault_events();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, "qp_failure");
  EXPECT_EQ(events[1].step, 12);
  EXPECT_EQ(events[1].t, 7.0);
  // Key order, as the file holds them.
  const std::vector<std::pair<std::string, double>> timings = {{"loop_wall_s", 3.25},
                                                               {"simulate_wall_s", 3.5}};
  EXPECT_EQ(run.timings(), timings);
  // The run's own keys stay beside the fields.
  EXPECT_EQ(run.document()["qp"]["solves"], 7000);
  EXPECT_EQ(run.document()["controller"], "clf_ecbf_qp");
  fs::remove_all(dir);
}

TEST(RunJson, NoFailureIsNull) {
  RunJsonFields fields = Fields();
  fields.failure.reset();
  json document = json::object();
  SetRunJsonFields(fields, document);
  EXPECT_TRUE(document["failure"].is_null());
  EXPECT_FALSE(RunJson(document, "run.json").failure().has_value());
}

TEST(RunJson, MissingOrMistypedKeysNameTheKeyPath) {
  json missing = Document();
  missing["counts"].erase("touchdowns");
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.counts(); }, missing), "counts.touchdowns");
  json no_status = Document();
  no_status.erase("status");
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.status(); }, no_status), "status");
  json wrong_type = Document();
  wrong_type["render"]["fps"] = "thirty";
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.render(); }, wrong_type), "render.fps");
  json bad_event = Document();
  bad_event["faults"]["events"][1].erase("step");
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.fault_events(); }, bad_event),
            "faults.events[1].step");
  json bad_failure = Document();
  bad_failure["failure"]["reason"] = 3;
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.failure(); }, bad_failure), "failure.reason");
  // A reader needs only the keys it reads.
  EXPECT_EQ(KeyOfError([](const RunJson& run) { run.status(); }, missing), "(accepted)");
}

TEST(RunJson, AFileThatIsNoObjectIsRefused) {
  const fs::path dir = test::FreshScratchDir("run_files_run_json_array");
  const std::string path = (dir / "run.json").string();
  WriteJson(path, json::array({1, 2}));
  try {
    RunJson::Read(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), path);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stonewalk::run_files
