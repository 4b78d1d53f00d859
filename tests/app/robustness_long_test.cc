// `stonewalk robustness` on tiny grids of real runs (labelled long): one direction, one
// phase, a short course writes a robustness.json whose edge is one resolution wide, whose
// pendulum is the robot's and whose bound lies where the pendulum's physics puts it; a
// latency search finds its edge one tick wide.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/json_file.h"
#include "support/shell_command.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using test::Scratch;
using test::Stonewalk;

// One direction (forward), one phase, a 6-step course; seed 21 (not a held-out one).
TEST(RobustnessCli, TinyPushGridWritesAnEnvelopeOneNewtonSecondWide) {
  const fs::path out = Scratch("tiny-push");
  fs::remove_all(out);
  const test::Command c =
      Stonewalk("robustness case1 --out " + out.string() +
                " --seeds 21 --steps 6 --push-step 3 --directions 1 --phases 0.25 --only push "
                "--max-impulse 60 --jobs 1");
  ASSERT_EQ(c.status, 0) << c.err;
  const nlohmann::json doc = ReadJson((out / "robustness.json").string());
  ASSERT_EQ(doc["nominal"].size(), 1u);
  const nlohmann::json& nominal = doc["nominal"][0];
  ASSERT_TRUE(nominal["passed"].get<bool>());
  // The pendulum of the robot: its whole mass, the centre of mass about a metre up.
  EXPECT_NEAR(nominal["mass_kg"].get<double>(), 79.5, 5.0);
  EXPECT_GT(nominal["com_height_m"].get<double>(), 0.7);
  EXPECT_LT(nominal["com_height_m"].get<double>(), 1.1);
  ASSERT_EQ(doc["pushes"].size(), 1u);
  const nlohmann::json& push = doc["pushes"][0];
  EXPECT_EQ(push["direction_deg"].get<double>(), 0.0);
  const double survived = push["survived_Ns"].get<double>();
  EXPECT_GE(survived, 0.0);
  EXPECT_LE(survived, 60.0);
  EXPECT_EQ(survived, std::round(survived));
  if (!push["failed_Ns"].is_null()) {
    EXPECT_EQ(push["failed_Ns"].get<double>(), survived + 1.0);
  }
  // The bound: a forward push stopped by CoP (±8 cm), ±2.5 cm of window and the step
  // timing changes the centre of mass's speed by J/m; the pendulum can take up less than
  // ω·(a + w + what timing adds) ≈ 3.2 s⁻¹ × 0.5 m here, and more than nothing.
  const double bound = push["bound_Ns"].get<double>();
  const double mass = nominal["mass_kg"].get<double>();
  EXPECT_GT(bound / mass, 0.05);
  EXPECT_LT(bound / mass, 1.6);
  EXPECT_NEAR(push["ratio"].get<double>(), survived / bound, 1e-9);
  EXPECT_EQ(doc["envelope"].size(), 1u);
  EXPECT_GT(fs::file_size(out / "envelope.png"), 1000u);
  EXPECT_GT(fs::file_size(out / "envelope.svg"), 1000u);
  const std::string html = test::ReadText(out / "index.html");
  EXPECT_NE(html.find("envelope.png"), std::string::npos);
  // Nothing left of the runs it made, nor of its staging.
  EXPECT_FALSE(fs::exists(out / "cases"));
  for (const auto& entry : fs::directory_iterator(out.parent_path())) {
    EXPECT_EQ(entry.path().string().find(out.string() + ".partial"), std::string::npos);
  }
}

// A latency the controller cannot live with exists below the search's 40 ticks; the edge is
// one tick wide.
TEST(RobustnessCli, TinyMismatchSearchFindsALatencyEdgeOneTickWide) {
  const fs::path out = Scratch("tiny-mismatch");
  fs::remove_all(out);
  const test::Command c =
      Stonewalk("robustness case1 --out " + out.string() +
                " --seeds 21 --steps 6 --push-step 3 --only mismatch --keys sensing.latency_ticks");
  ASSERT_EQ(c.status, 0) << c.err;
  const nlohmann::json doc = ReadJson((out / "robustness.json").string());
  ASSERT_EQ(doc["mismatch"].size(), 1u);
  const nlohmann::json& side = doc["mismatch"][0];
  EXPECT_EQ(side["key"], "sensing.latency_ticks");
  EXPECT_EQ(side["side"], "high");
  ASSERT_FALSE(side["fails_at"].is_null()) << "40 ticks of latency passed";
  EXPECT_EQ(side["fails_at"].get<double>(), side["passes_to"].get<double>() + 1.0);
  EXPECT_TRUE(doc["pushes"].empty());
  ASSERT_EQ(doc["mismatch_ranges"].size(), 1u);
  EXPECT_EQ(doc["mismatch_ranges"][0]["high"], side["passes_to"]);
}

}  // namespace
}  // namespace stonewalk
