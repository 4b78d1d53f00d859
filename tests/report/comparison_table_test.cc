// The controllers-compared table: a suite's scenarios.csv read back (errors name the file,
// line and column), laid out a row per controller and a column group per course, shown
// on the demo index; and the shipped held-out totals are what the README's table says.
#include "report/comparison_table.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "report/html_report.h"
#include "synthetic_run.h"
#include "test_util.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::ScratchPath;

constexpr const char* kHeader =
    "scenario,runs,passed,touchdowns,within_tolerance,barrier_min,barrier_active_fraction,"
    "mean_torque_norm,cost_of_transport,seed_first,seed_last\n";

fs::path WriteScenarios(const fs::path& dir, const std::string& rows) {
  fs::create_directories(dir);
  const fs::path path = dir / "scenarios.csv";
  std::ofstream(path) << kHeader << rows;
  return path;
}

TEST(ComparisonTable, ARowPerControllerInTheComparisonsOrder) {
  const fs::path dir = ScratchPath("comparison_order");
  // File order is not the table's: the suite sorts scenarios by name.
  const fs::path csv =
      WriteScenarios(dir,
                     "case1-library,20,8,320,313,-0.034,0.11,175,1.09,1001,1020\n"
                     "case1-planned,20,20,600,600,0,0.30,177,0.50,1001,1020\n"
                     "case2-gait,20,0,108,95,,0.23,155,1.26,1001,1020\n"
                     "case2-planned,20,19,600,588,-0.049,0.31,174,0.47,1001,1020\n");
  const std::vector<ScenarioTotalsRow> rows = ReadScenarioTotals(csv.string());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].course, "case1");
  EXPECT_EQ(rows[0].controller, "library");
  EXPECT_TRUE(std::isnan(rows[2].barrier_min));  // an empty field: no barrier was active
  const std::string html = ComparisonTableHtml(rows);
  const size_t planned = html.find("planned (pendulum");
  const size_t gait = html.find("gait + ECBF");
  const size_t library = html.find("library + ECBF");
  ASSERT_NE(planned, std::string::npos) << html;
  ASSERT_NE(gait, std::string::npos) << html;
  ASSERT_NE(library, std::string::npos) << html;
  EXPECT_LT(planned, gait);
  EXPECT_LT(gait, library);
  EXPECT_LT(html.find(">case1<"), html.find(">case2<"));
  EXPECT_NE(html.find("Seeds 1001&ndash;1020, 20 runs per cell"), std::string::npos) << html;
  // planned on case2: 19 of 20 runs, 588 of 600 inside, the lowest barrier -49 mm.
  EXPECT_NE(html.find("<td>19/20</td><td>588/600</td><td>-49.0</td><td>0.31</td><td>174</td>"
                      "<td>0.47</td>"),
            std::string::npos)
      << html;
  // The gait has no case1 row, and on case2 no barrier minimum.
  EXPECT_NE(html.find("<td colspan=\"6\">&mdash;</td><td>0/20</td><td>95/108</td><td>&mdash;"),
            std::string::npos)
      << html;
  fs::remove_all(dir);
}

TEST(ComparisonTable, AMalformedFileNamesItsLineAndColumn) {
  const fs::path dir = ScratchPath("comparison_bad");
  struct Case {
    const char* rows;
    int line;
    const char* key;
  };
  for (const Case& c : {Case{"case1-planned,20,20,600,600,0,0.3,177,0.5,1001,1020\n"
                             "case2-planned,20,many,600,600,0,0.3,177,0.5,1001,1020\n",
                             3, "passed"},
                        Case{"flat,5,4,250,249,,0,140,0.37,1001,1005\n", 2, "scenario"}}) {
    const fs::path csv = WriteScenarios(dir, c.rows);
    try {
      ReadScenarioTotals(csv.string());
      ADD_FAILURE() << "no error for " << c.rows;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), csv.string());
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
    }
  }
  std::ofstream(dir / "short.csv") << "scenario,runs\ncase1-planned,20\n";
  EXPECT_THROW(ReadScenarioTotals((dir / "short.csv").string()), InputError);
  fs::remove_all(dir);
}

TEST(DemoIndex, ShowsTheComparisonOrSaysItIsMissing) {
  const fs::path out = ScratchPath("demo_comparison");
  testing::WriteSyntheticRun((out / "flat").string(), "flat");
  const fs::path csv =
      WriteScenarios(out / "eval", "case1-planned,20,20,600,600,0,0.30,177,0.50,1001,1020\n");
  WriteDemoIndex(out.string(), {"flat"}, csv.string());
  std::string html = ReadText((out / "index.html").string());
  EXPECT_NE(html.find("<table id=\"comparison\">"), std::string::npos);
  EXPECT_NE(html.find("<td>20/20</td><td>600/600</td>"), std::string::npos);

  WriteDemoIndex(out.string(), {"flat"}, (out / "absent.csv").string());
  html = ReadText((out / "index.html").string());
  EXPECT_EQ(html.find("<table id=\"comparison\">"), std::string::npos);
  EXPECT_NE(html.find("absent.csv is missing"), std::string::npos);

  // A malformed file is an error, and the old index stays.
  std::ofstream(csv) << kHeader << "case1-planned,20,x,600,600,0,0.3,177,0.5,1001,1020\n";
  EXPECT_THROW(WriteDemoIndex(out.string(), {"flat"}, csv.string()), InputError);
  EXPECT_NE(ReadText((out / "index.html").string()).find("absent.csv is missing"),
            std::string::npos);
  fs::remove_all(out);
}

// A value as the README's table writes it: the same digits as the demo index's.
std::string Cell(const char* format, double value) {
  if (!std::isfinite(value)) return "–";
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

TEST(ShippedComparison, TheReadmeTableHoldsTheShippedTotals) {
  const std::vector<ScenarioTotalsRow> rows = ReadScenarioTotals(DefaultComparisonPath());
  ASSERT_FALSE(rows.empty());
  const std::string readme = ReadText(STONEWALK_SOURCE_DIR "/README.md");
  std::vector<std::string> controllers;
  for (const ScenarioTotalsRow& r : rows) {
    EXPECT_EQ(r.seed_first, 1001) << r.course << "-" << r.controller << ": not the held-out seeds";
    EXPECT_EQ(r.seed_last, 1020) << r.course << "-" << r.controller;
    EXPECT_LE(r.passed, r.runs);
    EXPECT_LE(r.within_tolerance, r.touchdowns);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
  }
  // Each controller's README row: "| pass | inside | min h | active | ‖u‖ | CoT |", each
  // cell the courses' values in file order, joined by " / " (inside by ", ").
  for (const std::string& controller : controllers) {
    std::string pass, inside, min_h, active, torque, cot;
    for (const ScenarioTotalsRow& r : rows) {
      if (r.controller != controller) continue;
      const bool first = pass.empty();
      const std::string sep = first ? "" : " / ";
      pass += sep + std::to_string(r.passed);
      inside += (first ? "" : ", ") + std::to_string(r.within_tolerance) + "/" +
                std::to_string(r.touchdowns);
      min_h += sep + Cell("%.1f", r.barrier_min * 1000.0);
      active += sep + Cell("%.2f", r.barrier_active_fraction);
      torque += sep + Cell("%.0f", r.mean_torque_norm);
      cot += sep + Cell("%.2f", r.cost_of_transport);
    }
    const std::string row = "| " + pass + " | " + inside + " | " + min_h + " | " + active + " | " +
                            torque + " | " + cot + " |";
    EXPECT_NE(readme.find(row), std::string::npos)
        << "README.md has no row ending " << row << " for " << controller;
  }
}

}  // namespace
}  // namespace stonewalk
