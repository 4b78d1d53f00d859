// The walking controller's settings table (sim/walking_settings.h): every key reaches a
// field of its own, a value round-trips through run.json's form, bad values are refused
// with the file, line and key, docs/controller_settings.md lists every key with its
// default, and the QP's yaw moment bound is one the sole's friction can give.
#include "sim/walking_settings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.h"
#include "model/model.h"

namespace stonewalk {
namespace {

ControllerSettingValue Number(const std::string& table, const std::string& key, double value,
                              int line = 7) {
  ControllerSettingValue v;
  v.table = table;
  v.key = key;
  v.kind = SettingKind::kNumber;
  v.number = value;
  v.file = "s.toml";
  v.line = line;
  return v;
}

ControllerSettingValue Integer(const std::string& table, const std::string& key, int value) {
  ControllerSettingValue v = Number(table, key, value);
  v.kind = SettingKind::kInteger;
  return v;
}

// The message InputError gives for applying `value` to the defaults ("" if none).
std::string ErrorOf(const ControllerSettingValue& value) {
  WalkingControllerSettings settings;
  try {
    ApplyControllerSettings({value}, &settings);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WalkingSettings, TheDefaultsAreTheStructsOwn) {
  const nlohmann::json a = ControllerSettingsJson(DefaultWalkingControllerSettings());
  const nlohmann::json b = ControllerSettingsJson(WalkingControllerSettings{});
  EXPECT_EQ(a, b);
  EXPECT_DOUBLE_EQ(a["qp"]["epsilon"].get<double>(), 0.045);
  EXPECT_DOUBLE_EQ(a["planned"]["single_support"].get<double>(), 0.55);
}

// The QP's bound on a stance sole's yaw moment, |m_z| ≤ c·f_z, must be a moment the ground
// can give: sliding friction μ·f_z spread evenly over the flat sole resists a turn about its
// centre with μ·f_z times the mean distance of the sole's area from that centre. With the
// QP's own friction margin μ = 0.6 the default c = 0.04 m lies just inside it (0.041 m for
// the 0.24 × 0.10 m box); the model's friction is 1.
TEST(WalkingSettings, TheYawMomentBoundIsATurnTheSolesFrictionCanResist) {
  const ModelPtr model = LoadModel(DefaultModelPath());
  const int foot = mj_name2id(model.get(), mjOBJ_GEOM, "left_foot");
  ASSERT_GE(foot, 0);
  const double half_length = model->geom_size[3 * foot],
               half_width = model->geom_size[3 * foot + 1];
  constexpr int kCells = 400;  // midpoint rule over the sole
  double distance_sum = 0.0;
  for (int i = 0; i < kCells; ++i) {
    for (int j = 0; j < kCells; ++j) {
      const double x = ((i + 0.5) / kCells - 0.5) * 2.0 * half_length;
      const double y = ((j + 0.5) / kCells - 0.5) * 2.0 * half_width;
      distance_sum += std::hypot(x, y);
    }
  }
  const double mean_distance = distance_sum / (kCells * kCells);
  EXPECT_NEAR(mean_distance, 0.0684, 5e-4);
  const ContactLimits& limits = DefaultWalkingControllerSettings().controller.qp.contact;
  EXPECT_LE(limits.yaw_moment_arm, limits.friction * mean_distance);
  EXPECT_LE(limits.friction, model->geom_friction[3 * foot]);
}

TEST(WalkingSettings, EveryKeyReachesAFieldOfItsOwnAndRoundTrips) {
  WalkingControllerSettings settings;
  std::set<void*> fields;
  std::set<std::string> names;
  std::vector<ControllerSettingValue> values;
  int n = 0;
  for (const ControllerSetting& s : ControllerSettingTable()) {
    EXPECT_TRUE(fields.insert(s.field(settings)).second)
        << s.table << "." << s.key << " shares a field";
    EXPECT_TRUE(names.insert(std::string(s.table) + "." + s.key).second) << "twice: " << s.key;
    ++n;
    if (s.kind == SettingKind::kBoolean) {
      ControllerSettingValue v = Number(s.table, s.key, 0);
      v.kind = SettingKind::kBoolean;
      v.boolean = true;
      values.push_back(v);
    } else if (s.kind == SettingKind::kInteger) {
      values.push_back(Integer(s.table, s.key, static_cast<int>(s.min) + n % 3));
    } else {
      values.push_back(Number(s.table, s.key, s.min + (s.max - s.min) * (0.1 + 0.01 * (n % 50))));
    }
  }
  ApplyControllerSettings(values, &settings);
  const nlohmann::json j = ControllerSettingsJson(settings);
  for (const ControllerSettingValue& v : values) {
    const nlohmann::json& got = j[v.table][v.key];
    if (v.kind == SettingKind::kBoolean) {
      EXPECT_EQ(got.get<bool>(), true) << v.key;
    } else {
      EXPECT_DOUBLE_EQ(got.get<double>(), v.number) << v.table << "." << v.key;
    }
  }
}

TEST(WalkingSettings, BadValuesNameTheFileLineAndKey) {
  EXPECT_EQ(ErrorOf(Number("planned", "swing_clearance", 0.07)), "");
  const std::string range = ErrorOf(Integer("planned", "samples", 3));
  EXPECT_NE(range.find("s.toml:7"), std::string::npos) << range;
  EXPECT_NE(range.find("controller.planned.samples"), std::string::npos) << range;
  EXPECT_NE(range.find("[8, 200]"), std::string::npos) << range;
  EXPECT_NE(ErrorOf(Number("planned", "samples", 12.5)).find("expected an integer"),
            std::string::npos);
  const std::string key = ErrorOf(Number("planned", "swing_clearence", 0.07));
  EXPECT_NE(
      key.find("controller.planned.swing_clearence: unknown key (did you mean swing_clearance?)"),
      std::string::npos)
      << key;
  EXPECT_NE(ErrorOf(Number("plannd", "samples", 12)).find("controller.plannd: unknown table"),
            std::string::npos);
  ControllerSettingValue flag = Number("hzd", "hip_velocity", 1.0);
  EXPECT_NE(ErrorOf(flag).find("expected true or false"), std::string::npos);
}

TEST(WalkingSettings, TheDocsListEveryKeyWithItsDefault) {
  std::ifstream in(STONEWALK_SOURCE_DIR "/docs/controller_settings.md");
  ASSERT_TRUE(in) << "docs/controller_settings.md";
  std::map<std::string, std::map<std::string, std::string>> listed;  // table → key → default
  std::string table;
  const std::regex heading(R"(^## \[controller\.(\w+)\])"), row(R"(^\| `(\w+)` \| ([^|]+) \|)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) table = m[1];
    if (std::regex_search(line, m, row)) listed[table][m[1]] = m[2];
  }
  const nlohmann::json defaults = ControllerSettingsJson(WalkingControllerSettings{});
  size_t count = 0;
  for (const ControllerSetting& s : ControllerSettingTable()) {
    ++count;
    ASSERT_TRUE(listed[s.table].count(s.key)) << s.table << "." << s.key << " is not in the docs";
    const std::string text = listed[s.table][s.key];
    const nlohmann::json& value = defaults[s.table][s.key];
    if (value.is_boolean()) {
      EXPECT_EQ(text.substr(0, text.find(' ')), value.get<bool>() ? "true" : "false") << s.key;
    } else {
      EXPECT_NEAR(std::stod(text), value.get<double>(),
                  1e-9 * (1.0 + std::abs(value.get<double>())))
          << s.key;
    }
  }
  size_t rows = 0;
  for (const auto& [t, keys] : listed) rows += keys.size();
  EXPECT_EQ(rows, count) << "the docs list keys the table does not have";
}

// Every table can be written in a scenario file beside the [controller] switches (a table
// named like a switch, as `barriers` once was, could not): its first key at its default,
// with `barriers = false` set too, parses and applies.
TEST(WalkingSettings, EveryTableIsWritableBesideTheControllerSwitches) {
  const nlohmann::json defaults = ControllerSettingsJson(WalkingControllerSettings{});
  std::set<std::string> tables;
  for (const ControllerSetting& s : ControllerSettingTable()) {
    if (!tables.insert(s.table).second) continue;
    const nlohmann::json& value = defaults[s.table][s.key];
    std::ostringstream text;
    text << "[controller]\nbarriers = false\n[controller." << s.table << "]\n"
         << s.key << " = "
         << (value.is_boolean() ? (value.get<bool>() ? "true" : "false") : value.dump()) << "\n";
    WalkingControllerSettings settings;
    Scenario scenario;
    ASSERT_NO_THROW(scenario = ParseScenario(text.str(), "s.toml")) << text.str();
    EXPECT_FALSE(scenario.controller.barriers) << s.table;
    ASSERT_EQ(scenario.controller.settings.size(), 1u) << s.table;
    ASSERT_NO_THROW(ApplyControllerSettings(scenario.controller.settings, &settings)) << s.table;
    EXPECT_EQ(ControllerSettingsJson(settings)[s.table][s.key], value) << s.table << "." << s.key;
  }
  EXPECT_GE(tables.size(), 4u);
}

}  // namespace
}  // namespace stonewalk
