#include "core/scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace stonewalk {
namespace {

// Parses `text` and returns the InputError it raises (fails the test if none).
InputError ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "bad.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(Scenario, BuiltinsMatchTheFilesUnderAssets) {
  for (const auto& name : BuiltinScenarioNames()) {
    std::ifstream in(std::string(STONEWALK_SOURCE_DIR) + "/assets/scenarios/" + name + ".toml");
    std::stringstream text;
    text << in.rdbuf();
    const Scenario from_file = ParseScenario(text.str(), name + ".toml");
    const Scenario builtin = LoadScenario(name);
    EXPECT_EQ(builtin.name, name);
    EXPECT_EQ(builtin.walk.steps, from_file.walk.steps);
    EXPECT_DOUBLE_EQ(builtin.terrain.length.min, from_file.terrain.length.min);
    EXPECT_DOUBLE_EQ(builtin.terrain.width.max, from_file.terrain.width.max);
  }
}

TEST(Scenario, PaperRangesOfTheBuiltinCases) {
  const Scenario c1 = LoadScenario("case1"), c2 = LoadScenario("case2"), c3 = LoadScenario("case3");
  EXPECT_DOUBLE_EQ(c1.terrain.length.min, 0.22);
  EXPECT_DOUBLE_EQ(c1.terrain.length.max, 0.50);
  EXPECT_DOUBLE_EQ(c2.terrain.width.min, 0.12);
  EXPECT_DOUBLE_EQ(c2.terrain.width.max, 0.33);
  EXPECT_DOUBLE_EQ(c3.terrain.length.min, 0.24);
  EXPECT_DOUBLE_EQ(c3.terrain.width.min, 0.20);
  EXPECT_DOUBLE_EQ(c3.terrain.tolerance, 0.025);
}

TEST(Scenario, ExplicitTargetsSetTheStepCount) {
  const Scenario s =
      ParseScenario("[terrain]\ntargets = [[0.22, 0.12], [0.5, 0.33], [0.3, 0.2]]\n", "t.toml");
  ASSERT_EQ(s.terrain.targets.size(), 3u);
  EXPECT_EQ(s.walk.steps, 3);
  EXPECT_DOUBLE_EQ(s.terrain.targets[1][0], 0.5);
  EXPECT_DOUBLE_EQ(s.terrain.targets[1][1], 0.33);
}

TEST(Scenario, UnknownKeyIsNamedWithItsLine) {
  const InputError e = ErrorOf("[walk]\nspeed = 0.6\nstesp = 3\n");
  EXPECT_EQ(e.key(), "walk.stesp");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.file(), "bad.toml");
  EXPECT_NE(std::string(e.what()).find("bad.toml:3: walk.stesp: unknown key"), std::string::npos);
}

TEST(Scenario, ControllerReferenceIsPlannedUnlessGaitIsChosen) {
  EXPECT_EQ(ParseScenario("[walk]\nsteps = 3\n", "a.toml").controller.reference,
            ReferenceKind::kPlanned);
  EXPECT_EQ(ParseScenario("[controller]\nreference = \"gait\"\n", "a.toml").controller.reference,
            ReferenceKind::kGait);
  EXPECT_EQ(ParseScenario("[controller]\nreference = \"planned\"\n", "a.toml").controller.reference,
            ReferenceKind::kPlanned);
  for (const char* text :
       {"[controller]\nreference = \"hzd\"\n", "[controller]\nreference = 1\n"}) {
    const InputError e = ErrorOf(text);
    EXPECT_EQ(e.key(), "controller.reference") << text;
    EXPECT_EQ(e.line(), 2) << text;
  }
  EXPECT_EQ(ErrorOf("[controller]\nrefrence = \"gait\"\n").key(), "controller.refrence");
  EXPECT_EQ(ParseScenario("[controller]\nreference = \"library\"\n", "a.toml").controller.reference,
            ReferenceKind::kLibrary);
  // `flat` walks on the gait library, the stepping-stone cases on the planned reference;
  // all with the step barriers.
  for (const std::string& name : BuiltinScenarioNames()) {
    const Scenario scenario = LoadScenario(name);
    EXPECT_EQ(scenario.controller.reference,
              name == "flat" ? ReferenceKind::kLibrary : ReferenceKind::kPlanned)
        << name;
    EXPECT_TRUE(scenario.controller.barriers) << name;
  }
}

TEST(Scenario, ControllerSwitchesAreBooleansAndTheLibraryNeedsItsReference) {
  const Scenario defaults = ParseScenario("[walk]\nsteps = 3\n", "a.toml");
  EXPECT_TRUE(defaults.controller.barriers);
  EXPECT_TRUE(defaults.controller.dcm_feedback);
  EXPECT_TRUE(defaults.controller.swing_placement);
  const Scenario off = ParseScenario(
      "[controller]\nbarriers = false\ndcm_feedback = false\nswing_placement = false\n", "a.toml");
  EXPECT_FALSE(off.controller.barriers);
  EXPECT_FALSE(off.controller.dcm_feedback);
  EXPECT_FALSE(off.controller.swing_placement);
  for (const char* key : {"barriers", "dcm_feedback", "swing_placement"}) {
    const std::string text = std::string("[controller]\n") + key + " = \"no\"\n";
    const InputError e = ErrorOf(text.c_str());
    EXPECT_EQ(e.key(), std::string("controller.") + key);
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_EQ(
      ParseScenario("[controller]\nreference = \"library\"\nlibrary = \"l.json\"\n", "dir/a.toml")
          .controller.library,
      "dir/l.json");
  const InputError e = ErrorOf("[controller]\nreference = \"gait\"\nlibrary = \"l.json\"\n");
  EXPECT_EQ(e.key(), "controller.library");
  EXPECT_EQ(e.line(), 3);
}

// The library's additions have their defaults (phase_from_entry and monotone_phase off,
// the others on), switch one by one, and are refused with another reference (they do
// nothing there).
TEST(Scenario, LibraryAdditionsAreReadOnlyWithTheLibrary) {
  const Scenario on = ParseScenario("[controller]\nreference = \"library\"\n", "a.toml");
  EXPECT_FALSE(on.controller.phase_from_entry);
  EXPECT_TRUE(on.controller.early_unload);
  EXPECT_TRUE(on.controller.transition_blend);
  EXPECT_FALSE(on.controller.monotone_phase);
  EXPECT_TRUE(on.controller.step_preview);
  const auto off_by_default = [](const std::string& key) {
    return key == "phase_from_entry" || key == "monotone_phase";
  };
  for (const char* key :
       {"phase_from_entry", "early_unload", "transition_blend", "monotone_phase", "step_preview"}) {
    // Each key flips its default.
    const bool value = off_by_default(key);
    const std::string library = std::string("[controller]\nreference = \"library\"\n") + key +
                                " = " + (value ? "true" : "false") + "\n";
    const Scenario flipped = ParseScenario(library, "a.toml");
    EXPECT_EQ(flipped.controller.phase_from_entry, std::string(key) == "phase_from_entry");
    EXPECT_EQ(flipped.controller.early_unload, std::string(key) != "early_unload");
    EXPECT_EQ(flipped.controller.transition_blend, std::string(key) != "transition_blend");
    EXPECT_EQ(flipped.controller.monotone_phase, std::string(key) == "monotone_phase");
    EXPECT_EQ(flipped.controller.step_preview, std::string(key) != "step_preview");
    const std::string gait =
        std::string("[controller]\nreference = \"gait\"\n") + key + " = false\n";
    const InputError e = ErrorOf(gait.c_str());
    EXPECT_EQ(e.key(), std::string("controller.") + key);
    EXPECT_EQ(e.line(), 3);
  }
}

// [model] and [sensing]: nominal by default, read when given, and values that describe
// another robot (no friction, a negative mass, a latency of ten seconds) are refused.
TEST(Scenario, ModelMismatchAndSensingKeys) {
  const Scenario plain = ParseScenario("[walk]\nsteps = 3\n", "a.toml");
  EXPECT_TRUE(plain.model.nominal());
  EXPECT_TRUE(plain.sensing.exact());
  const Scenario s = ParseScenario(
      "[model]\nmass_scale = 1.15\nfriction = 0.5\nspring_stiffness_scale = 0.7\n"
      "torque_limit_scale = 0.8\n[sensing]\nlatency_ticks = 2\njoint_noise = 0.002\nimu_noise = "
      "0.001\n",
      "a.toml");
  EXPECT_EQ(s.model.mass_scale, 1.15);
  EXPECT_EQ(s.model.friction, 0.5);
  EXPECT_EQ(s.model.spring_stiffness_scale, 0.7);
  EXPECT_EQ(s.model.torque_limit_scale, 0.8);
  EXPECT_EQ(s.sensing.latency_ticks, 2);
  EXPECT_EQ(s.sensing.joint_noise, 0.002);
  EXPECT_EQ(s.sensing.imu_noise, 0.001);
  EXPECT_FALSE(s.model.nominal());
  EXPECT_FALSE(s.sensing.exact());
  const std::pair<const char*, const char*> bad[] = {
      {"[model]\nmass_scale = -1\n", "model.mass_scale"},
      {"[model]\nfriction = 0\n", "model.friction"},
      {"[model]\nspring_stiffness_scale = 0\n", "model.spring_stiffness_scale"},
      {"[model]\ntorque_limit_scale = 5\n", "model.torque_limit_scale"},
      {"[model]\ndensity = 2\n", "model.density"},
      {"[sensing]\nlatency_ticks = 10000\n", "sensing.latency_ticks"},
      {"[sensing]\nlatency_ticks = 1.5\n", "sensing.latency_ticks"},
      {"[sensing]\njoint_noise = -0.1\n", "sensing.joint_noise"},
  };
  for (const auto& [text, key] : bad) {
    const InputError e = ErrorOf(text);
    EXPECT_EQ(e.key(), key) << text;
    EXPECT_EQ(e.line(), 2) << text;
  }
}

TEST(Scenario, ControllerGaitFileIsReadFromTheScenarioDirectory) {
  EXPECT_EQ(ParseScenario("[walk]\nsteps = 3\n", "dir/a.toml").controller.gait, "");
  const char* gait = "[controller]\nreference = \"gait\"\n";
  EXPECT_EQ(ParseScenario(std::string(gait) + "gait = \"g.json\"\n", "dir/a.toml").controller.gait,
            "dir/g.json");
  EXPECT_EQ(
      ParseScenario(std::string(gait) + "gait = \"/abs/g.json\"\n", "dir/a.toml").controller.gait,
      "/abs/g.json");
  for (const std::string& text :
       {std::string(gait) + "gait = 3\n", std::string(gait) + "gait = \"\"\n",
        std::string("[controller]\ngait = \"g.json\"\n"),
        std::string("[controller]\nreference = \"planned\"\ngait = \"g.json\"\n")}) {
    const InputError e = ErrorOf(text.c_str());
    EXPECT_EQ(e.key(), "controller.gait") << text;
    EXPECT_EQ(e.line(), text.find("reference") == std::string::npos ? 2 : 3) << text;
  }
}

TEST(Scenario, BadValuesAreNamed) {
  struct Case {
    const char* text;
    const char* key;
  };
  const Case cases[] = {
      {"[walk]\nsteps = 0\n", "walk.steps"},
      {"[walk]\nsteps = 2.5\n", "walk.steps"},
      {"[walk]\nspeed = nan\n", "walk.speed"},
      {"[walk]\nspeed = \"fast\"\n", "walk.speed"},
      {"[terrain]\nlength = { min = -0.3, max = 0.4 }\n", "terrain.length.min"},
      {"[terrain]\nlength = { min = 0.5, max = 0.3 }\n", "terrain.length"},
      {"[terrain]\nwidth = { min = 0.1 }\n", "terrain.width"},
      {"[terrain]\ntolerance = 0.5\n", "terrain.tolerance"},
      {"[terrain]\ntolerance = inf\n", "terrain.tolerance"},
      {"[terrain]\ntargets = [[0.3]]\n", "terrain.targets[0]"},
      {"[terrain]\ntargets = [[0.3, 0.2], [nan, 0.2]]\n", "terrain.targets[1]"},
      {"[terrain]\ntargets = []\n", "terrain.targets"},
      {"[render]\nwidth = 100000\n", "render.width"},
      {"walk = 3\n", "walk"},
      {"[physics]\n", "physics"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(ErrorOf(c.text).key(), c.key) << c.text;
  }
}

// [[inject]] keeps NaN and infinities as values (that is its purpose) and comes out in
// time order.
TEST(Scenario, InjectionsKeepNonFiniteValuesInTimeOrder) {
  const Scenario s = ParseScenario(
      "[[inject]]\nt = 0.5\nstate = \"qpos\"\nindex = 2\nvalue = -inf\n"
      "[[inject]]\nt = 0.3\nstate = \"qvel\"\nindex = 6\nvalue = nan\n"
      "[[inject]]\nt = 0.4\nstate = \"qvel\"\nindex = 0\nvalue = 1e12\n",
      "inject.toml");
  ASSERT_EQ(s.injections.size(), 3u);
  EXPECT_DOUBLE_EQ(s.injections[0].t, 0.3);
  EXPECT_EQ(s.injections[0].state, "qvel");
  EXPECT_EQ(s.injections[0].index, 6);
  EXPECT_TRUE(std::isnan(s.injections[0].value));
  EXPECT_DOUBLE_EQ(s.injections[1].value, 1e12);
  EXPECT_EQ(s.injections[2].state, "qpos");
  EXPECT_EQ(s.injections[2].value, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(ParseScenario("[walk]\nsteps = 2\n", "plain.toml").injections.empty());
}

TEST(Scenario, MalformedTomlNamesTheLine) {
  const InputError e = ErrorOf("[walk]\nspeed = 0.6\nsteps = = 3\n");
  EXPECT_EQ(e.line(), 3);
}

TEST(Scenario, UnknownNameAndMissingFile) {
  EXPECT_THROW(LoadScenario("case9"), InputError);
  EXPECT_THROW(LoadScenario("/nonexistent/x.toml"), InputError);
}

}  // namespace
}  // namespace stonewalk
