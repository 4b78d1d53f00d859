// report.html and index.html: every link resolves inside the folder, the metrics are
// shown, and a corrupted run directory gives exit 2 through the real binary with
// nothing written.
#include "report/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "report/figures.h"
#include "synthetic_run.h"
#include "test_util.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using testing::PageLinks;
using testing::ReadText;
using testing::ScratchPath;

// Each link is relative and names an existing file inside `root`.
void ExpectLinksResolve(const fs::path& page, const fs::path& root, size_t min_links) {
  const std::vector<std::string> links = PageLinks(ReadText(page.string()));
  EXPECT_GE(links.size(), min_links) << page;
  const fs::path base = page.parent_path();
  const fs::path canonical_root = fs::canonical(root);
  for (const auto& link : links) {
    EXPECT_EQ(link.find("://"), std::string::npos) << link << " is not relative";
    EXPECT_FALSE(fs::path(link).is_absolute()) << link;
    const fs::path target = base / link;
    ASSERT_TRUE(fs::is_regular_file(target)) << link << " from " << page << " does not resolve";
    const std::string inside = fs::canonical(target).string();
    EXPECT_EQ(inside.rfind(canonical_root.string(), 0), 0u) << link << " leaves " << root;
  }
}

TEST(RunReport, LinksResolveAndFiguresAreListed) {
  const fs::path dir = ScratchPath("links");
  testing::WriteSyntheticRun(dir.string());
  WriteRunReport(dir.string());
  const fs::path page = dir / "report.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  // Two links (PNG and SVG) per figure at least; no strip or video in this run.
  ExpectLinksResolve(page, dir, 2 * FigureSet().size());
  const std::string html = ReadText(page.string());
  for (const auto& figure : FigureSet()) {
    EXPECT_NE(html.find(std::string("figures/") + figure.name + ".png"), std::string::npos);
  }
  EXPECT_EQ(html.find("strip.png\""), std::string::npos);
  EXPECT_EQ(html.find("video.mp4\""), std::string::npos);
  for (const char* text : {"synthetic", "seed <b>7</b>", "completed", "simulate_wall_s"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  // No staging leftovers.
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
  }
  fs::remove_all(dir);
}

TEST(RunReport, EmbedsStripAndVideoWhenPresent) {
  const fs::path dir = ScratchPath("media");
  testing::WriteSyntheticRun(dir.string());
  cv::Mat strip(60, 200, CV_8UC3, cv::Scalar(40, 120, 200));
  ASSERT_TRUE(cv::imwrite((dir / "strip.png").string(), strip));
  cv::VideoWriter video((dir / "video.mp4").string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                        10, cv::Size(64, 48));
  ASSERT_TRUE(video.isOpened());
  for (int i = 0; i < 5; ++i) video.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(20 * i, 80, 160)));
  video.release();

  WriteRunReport(dir.string());
  const fs::path page = dir / "report.html";
  ExpectLinksResolve(page, dir, 2 * FigureSet().size() + 2);
  const std::string html = ReadText(page.string());
  EXPECT_NE(html.find("src=\"strip.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"video.mp4\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(RunReport, RebuildReplacesTheOldReport) {
  const fs::path dir = ScratchPath("rebuild");
  testing::WriteSyntheticRun(dir.string());
  fs::create_directories(dir / "figures");
  std::ofstream(dir / "figures" / "stale.png") << "old";
  std::ofstream(dir / "report.html") << "old";
  WriteRunReport(dir.string());
  EXPECT_FALSE(fs::exists(dir / "figures" / "stale.png"));
  EXPECT_NE(ReadText((dir / "report.html").string()), "old");
  fs::remove_all(dir);
}

TEST(DemoIndex, LinksEveryRunWithThePapersRanges) {
  const fs::path out = ScratchPath("demo");
  for (const char* name : {"flat", "case3"}) {
    testing::WriteSyntheticRun((out / name).string(), name);
    WriteRunReport((out / name).string());
  }
  WriteDemoIndex(out.string(), {"flat", "case3"});
  const fs::path index = out / "index.html";
  ExpectLinksResolve(index, out, 2);
  const std::string html = ReadText(index.string());
  EXPECT_NE(html.find("href=\"flat/report.html\""), std::string::npos);
  EXPECT_NE(html.find("href=\"case3/report.html\""), std::string::npos);
  // docs/method.md §1: case 3 draws ld from 24-47 cm and wd from 20-33 cm.
  EXPECT_NE(html.find("24&ndash;47 cm"), std::string::npos);
  EXPECT_NE(html.find("20&ndash;33 cm"), std::string::npos);
  fs::remove_all(out);
}

TEST(DemoIndex, CorruptedRunThrowsAndWritesNoIndex) {
  const fs::path out = ScratchPath("demo_bad");
  testing::WriteSyntheticRun((out / "flat").string());
  fs::remove(out / "flat" / "steps.csv");
  EXPECT_THROW(WriteDemoIndex(out.string(), {"flat"}), InputError);
  EXPECT_FALSE(fs::exists(out / "index.html"));
  fs::remove_all(out);
}

// --- Corrupted input through the real binary.

struct Corruption {
  const char* name;
  const char* file;  // the file the message must name
  const char* line;  // ":<line>" the message must name, or "" for none
  std::function<void(const fs::path&)> apply;
};

void ReplaceLine(const fs::path& path, int line_number, const std::string& text) {
  std::ifstream in(path);
  std::string all;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) all += (n == line_number ? text : line) + "\n";
  in.close();
  std::ofstream(path) << all;
}

std::string Line(const fs::path& path, int line_number) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == line_number) return line;
  }
  return "";
}

const std::vector<Corruption>& Corruptions() {
  static const std::vector<Corruption> cases = {
      {"missing trace", "trace.csv", "", [](const fs::path& d) { fs::remove(d / "trace.csv"); }},
      {"missing steps", "steps.csv", "", [](const fs::path& d) { fs::remove(d / "steps.csv"); }},
      {"missing stones", "stones.json", "",
       [](const fs::path& d) { fs::remove(d / "stones.json"); }},
      {"missing run.json", "run.json", "", [](const fs::path& d) { fs::remove(d / "run.json"); }},
      {"short trace row", "trace.csv", ":7",
       [](const fs::path& d) { ReplaceLine(d / "trace.csv", 7, "0.03,ss,left"); }},
      {"word in a number column", "trace.csv", ":12",
       [](const fs::path& d) {
         const std::string row = Line(d / "trace.csv", 12);
         ReplaceLine(d / "trace.csv", 12, "abc" + row.substr(row.find(',')));
       }},
      {"unknown domain", "trace.csv", ":20",
       [](const fs::path& d) {
         std::string row = Line(d / "trace.csv", 20);
         row.replace(row.find(",ss,"), 4, ",xx,");
         ReplaceLine(d / "trace.csv", 20, row);
       }},
      {"missing trace column", "trace.csv", ":1",
       [](const fs::path& d) {
         std::string header = Line(d / "trace.csv", 1);
         header.replace(header.find(",h1,"), 4, ",hx,");
         ReplaceLine(d / "trace.csv", 1, header);
       }},
      {"bad foot in steps", "steps.csv", ":3",
       [](const fs::path& d) {
         std::string row = Line(d / "steps.csv", 3);
         row.replace(row.find(",right,"), 7, ",middle,");
         ReplaceLine(d / "steps.csv", 3, row);
       }},
      {"empty steps file", "steps.csv", ":1",
       [](const fs::path& d) { std::ofstream(d / "steps.csv", std::ios::trunc); }},
      {"truncated run.json", "run.json", ":",
       [](const fs::path& d) {
         const std::string text = ReadText((d / "run.json").string());
         std::ofstream(d / "run.json", std::ios::trunc) << text.substr(0, text.size() / 2);
       }},
      {"malformed stones.json", "stones.json", ":3",
       [](const fs::path& d) { ReplaceLine(d / "stones.json", 3, "    {\"index\": 0,,"); }},
      {"run.json without status", "run.json", "",
       [](const fs::path& d) {
         std::string text = ReadText((d / "run.json").string());
         text.replace(text.find("\"status\""), 8, "\"state\"");
         std::ofstream(d / "run.json", std::ios::trunc) << text;
       }},
  };
  return cases;
}

TEST(ReportCommand, RebuildsTheReportOfAGoodRun) {
  const fs::path dir = ScratchPath("cli_good");
  testing::WriteSyntheticRun(dir.string());
  const testing::Command result = testing::RunStonewalk("report " + dir.string());
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "report.html"));
  for (const auto& figure : FigureSet()) {
    EXPECT_TRUE(fs::is_regular_file(dir / "figures" / (std::string(figure.name) + ".svg")));
    EXPECT_TRUE(fs::is_regular_file(dir / "figures" / (std::string(figure.name) + ".png")));
  }
  fs::remove_all(dir);
}

TEST(ReportCommand, EachCorruptedInputExitsTwoAndWritesNothing) {
  const fs::path base = ScratchPath("cli_bad");
  for (const auto& corruption : Corruptions()) {
    SCOPED_TRACE(corruption.name);
    const fs::path dir = base / "run";
    fs::remove_all(dir);
    testing::WriteSyntheticRun(dir.string());
    corruption.apply(dir);
    const std::vector<std::string> before = testing::Listing(dir.string());
    const testing::Command result = testing::RunStonewalk("report " + dir.string());
    EXPECT_EQ(result.status, 2) << result.err;
    const std::string named = std::string(corruption.file) + corruption.line;
    EXPECT_NE(result.err.find(named), std::string::npos) << result.err << " lacks " << named;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(testing::Listing(dir.string()), before) << "something was written";
    EXPECT_EQ(std::vector<fs::path>(fs::directory_iterator(base), {}).size(), 1u)
        << "staging left beside the run";
  }
  fs::remove_all(base);
}

TEST(ReportCommand, CorruptedInputKeepsAnOldReport) {
  const fs::path dir = ScratchPath("cli_keep");
  testing::WriteSyntheticRun(dir.string());
  WriteRunReport(dir.string());
  const std::vector<std::string> before = testing::Listing(dir.string());
  ReplaceLine(dir / "trace.csv", 30, "garbage");
  const std::vector<std::string> corrupted = testing::Listing(dir.string());
  const testing::Command result = testing::RunStonewalk("report " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.err.find("trace.csv:30"), std::string::npos) << result.err;
  EXPECT_EQ(testing::Listing(dir.string()), corrupted);
  EXPECT_NE(before, corrupted);  // the listing does see the edit
  fs::remove_all(dir);
}

TEST(ReportCommand, MissingDirectoryExitsTwo) {
  const fs::path dir = ScratchPath("cli_nowhere");
  const testing::Command result = testing::RunStonewalk("report " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace stonewalk
