#include "gait/gait_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.h"
#include "support/scratch.h"

namespace stonewalk::gait {
namespace {

// A scratch file of this test process (support/scratch.h).
std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = test::ScratchPath(name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(GaitConfig, ShippedConfigLoadsAndMatchesTheTargets) {
  const GaitConfig config = LoadGaitConfig(STONEWALK_SOURCE_DIR "/models/durus/gait_config.toml");
  EXPECT_DOUBLE_EQ(config.target.speed, 0.6);
  EXPECT_DOUBLE_EQ(config.target.step_length, 0.366);
  EXPECT_DOUBLE_EQ(config.target.step_width, 0.233);
  EXPECT_LE(config.solver.threads, 2);
}

TEST(GaitConfig, UnknownKeyNamesFileLineAndKey) {
  const std::string path = WriteTemp("gait_unknown.toml", "[target]\nspeed = 0.6\nsped = 0.7\n");
  try {
    LoadGaitConfig(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "target.sped");
  }
}

TEST(GaitConfig, OutOfRangeValueIsRejected) {
  const std::string path = WriteTemp("gait_range.toml", "[bounds]\ntorque = 400\n");
  EXPECT_THROW(LoadGaitConfig(path), InputError);
}

TEST(GaitConfig, OrdinaryWalkBoundsAreOffUnlessSet) {
  const GaitConfig unset = LoadGaitConfig(WriteTemp("gait_unset.toml", "[bounds]\ntorque = 200\n"));
  EXPECT_TRUE(std::isinf(unset.bounds.waist_angle));
  EXPECT_TRUE(std::isinf(unset.bounds.pelvis_forward_band));
  EXPECT_TRUE(std::isinf(unset.bounds.max_normal_force));
  EXPECT_TRUE(std::isinf(unset.bounds.pelvis_height_max));
  EXPECT_TRUE(std::isinf(unset.bounds.pelvis_height_min));
  EXPECT_TRUE(std::isinf(unset.bounds.pelvis_pitch));
  const GaitConfig set = LoadGaitConfig(
      WriteTemp("gait_set.toml",
                "[bounds]\nwaist_angle = 0.05\npelvis_forward_band = 0.03\nmax_normal_force = "
                "1200\npelvis_height_max = 0.96\npelvis_height_min = 0.94\npelvis_pitch = 0.03\n"));
  EXPECT_DOUBLE_EQ(set.bounds.pelvis_height_max, 0.96);
  EXPECT_DOUBLE_EQ(set.bounds.pelvis_height_min, 0.94);
  EXPECT_DOUBLE_EQ(set.bounds.pelvis_pitch, 0.03);
  EXPECT_DOUBLE_EQ(set.bounds.waist_angle, 0.05);
  EXPECT_DOUBLE_EQ(set.bounds.pelvis_forward_band, 0.03);
  EXPECT_DOUBLE_EQ(set.bounds.max_normal_force, 1200.0);
  EXPECT_THROW(LoadGaitConfig(WriteTemp("gait_waist.toml", "[bounds]\nwaist_angle = 0\n")),
               InputError);
  EXPECT_THROW(LoadGaitConfig(WriteTemp("gait_tall.toml", "[bounds]\npelvis_height_max = 2\n")),
               InputError);
  try {
    LoadGaitConfig(WriteTemp("gait_band.toml",
                             "[bounds]\npelvis_height_max = 0.95\npelvis_height_min = 0.96\n"));
    ADD_FAILURE() << "an empty height band was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "bounds.pelvis_height_min");
    EXPECT_EQ(e.line(), 3);
  }
}

}  // namespace
}  // namespace stonewalk::gait
