// stones.json: the schema, byte-identical output for equal inputs, a lossless round trip
// (through the file too), and errors that name the file and the offending key.
#include "run_files/stones_json.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "support/scratch.h"
#include "terrain/paper_courses.h"

namespace stonewalk::run_files {
namespace {

using nlohmann::json;
using terrain::Course;
using terrain::CourseSpec;
using terrain::GenerateCourse;
using terrain::testing::PaperCases;

TEST(StonesJson, HasTheDocumentedSchema) {
  const Course course = GenerateCourse(PaperCases(1)[3].spec);
  const json document = StonesToJson(course);
  ASSERT_TRUE(document.is_object());
  ASSERT_TRUE(document.at("stones").is_array());
  ASSERT_EQ(document.at("stones").size(), course.stones.size());
  for (size_t k = 0; k < course.stones.size(); ++k) {
    SCOPED_TRACE(k);
    const json& stone = document["stones"][k];
    EXPECT_EQ(stone.at("index").get<int>(), static_cast<int>(k));
    EXPECT_EQ(stone.at("foot").get<std::string>(), k % 2 == 0 ? "left" : "right");
    EXPECT_EQ(stone.at("target").size(), 2u);
    EXPECT_DOUBLE_EQ(stone.at("tolerance").get<double>(), 0.025);
    EXPECT_TRUE(stone.at("top_z").is_number());
    ASSERT_GE(stone.at("top_polygon").size(), 3u);
    for (const json& point : stone["top_polygon"]) EXPECT_EQ(point.size(), 2u);
    EXPECT_EQ(stone.at("center").size(), 3u);
    EXPECT_EQ(stone.at("half_size").size(), 3u);
    for (const json& h : stone["half_size"]) EXPECT_GT(h.get<double>(), 0.0);
    EXPECT_NEAR(stone.at("target_length").get<double>(), course.stones[k].target_length, 1e-6);
    EXPECT_NEAR(stone.at("target_width").get<double>(), course.stones[k].target_width, 1e-6);
    EXPECT_NEAR(stone["target"][0].get<double>(), course.stones[k].target.x(), 1e-6);
    EXPECT_NEAR(stone["target"][1].get<double>(), course.stones[k].target.y(), 1e-6);
  }
}

TEST(StonesJson, SameSeedSameBytesDifferentSeedDifferentBytes) {
  for (const auto& [name, spec] : PaperCases(5)) {
    SCOPED_TRACE(name);
    const std::string a = StonesToJson(GenerateCourse(spec)).dump(2);
    const std::string b = StonesToJson(GenerateCourse(spec)).dump(2);
    CourseSpec other = spec;
    other.seed = 6;
    const std::string c = StonesToJson(GenerateCourse(other)).dump(2);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
  }
}

TEST(StonesJson, RoundTripIsLossless) {
  const json document = StonesToJson(GenerateCourse(PaperCases(9)[1].spec));
  const Course read = StonesFromJson(document, "stones.json");
  EXPECT_EQ(StonesToJson(read).dump(), document.dump());
}

TEST(StonesJson, FileRoundTripIsExact) {
  const std::filesystem::path dir = test::FreshScratchDir("run_files_stones");
  const std::string path = (dir / "stones.json").string();
  const Course course = GenerateCourse(PaperCases(4)[3].spec);
  WriteStonesJson(path, course);
  const Course read = ReadStonesJson(path);
  ASSERT_EQ(read.stones.size(), course.stones.size());
  for (size_t k = 0; k < read.stones.size(); ++k) {
    SCOPED_TRACE(k);
    const terrain::Stone& a = read.stones[k];
    const terrain::Stone& b = course.stones[k];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.foot, b.foot);
    EXPECT_EQ(a.tolerance, b.tolerance);  // 1e-6 multiples, exact
    EXPECT_EQ(a.merged_with, b.merged_with);
    EXPECT_EQ(a.merged_with_platform, b.merged_with_platform);
    EXPECT_EQ(a.top_polygon.size(), b.top_polygon.size());
  }
  EXPECT_EQ(read.spec.seed, course.spec.seed);
  EXPECT_EQ(read.spec.source, path);
  EXPECT_EQ(StonesToJson(read).dump(), StonesToJson(course).dump());
  std::ofstream(path, std::ios::trunc) << "{\"stones\": 3}";
  try {
    ReadStonesJson(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.key(), "spec");
  }
  std::filesystem::remove_all(dir);
}

TEST(StonesJson, MalformedFilesNameTheKey) {
  const json good = StonesToJson(GenerateCourse(PaperCases(2)[2].spec));
  const auto key_of_error = [](const json& document) {
    try {
      StonesFromJson(document, "run/stones.json");
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), "run/stones.json");
      return error.key();
    }
    return std::string("(accepted)");
  };
  json missing = good;
  missing["stones"][3].erase("top_polygon");
  EXPECT_EQ(key_of_error(missing), "stones[3].top_polygon");
  json wrong_type = good;
  wrong_type["stones"][1]["tolerance"] = "wide";
  EXPECT_EQ(key_of_error(wrong_type), "stones[1].tolerance");
  json bad_foot = good;
  bad_foot["stones"][0]["foot"] = "middle";
  EXPECT_EQ(key_of_error(bad_foot), "stones[0].foot");
  json bad_spec = good;
  bad_spec["spec"]["tolerance"] = -1.0;
  EXPECT_EQ(key_of_error(bad_spec), "terrain.tolerance");
}

}  // namespace
}  // namespace stonewalk::run_files
