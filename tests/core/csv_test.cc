#include "core/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("stonewalk_core_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(Csv, WriterRoundTripsNumbersExactlyEnough) {
  const std::string path = TempFile("rt.csv", "");
  {
    CsvWriter w(path, {"t", "domain", "x"});
    for (int i = 0; i < 5; ++i) {
      w.field(i * 0.001);
      w.field(i % 2 ? "ss" : "ds");
      w.field(std::sqrt(2.0) * i);
      w.end_row();
    }
    w.field(1.0);
    w.field("ss");
    w.field(std::nan(""));
    w.end_row();
    w.close();
  }
  const CsvTable t = ReadCsv(path);
  ASSERT_EQ(t.rows.size(), 6u);
  EXPECT_EQ(t.rows[1][1], "ss");
  // %.9g keeps 9 significant digits.
  EXPECT_NEAR(t.number(3, t.column("x")), 3 * std::sqrt(2.0), 1e-8);
  EXPECT_TRUE(std::isnan(t.number(5, 2)));
}

TEST(Csv, MalformedValueNamesFileLineAndColumn) {
  const std::string path = TempFile("bad.csv", "t,x\n0,1\n0.001,abc\n");
  const CsvTable t = ReadCsv(path);
  try {
    t.numbers("x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "x");
    EXPECT_EQ(e.file(), path);
  }
}

TEST(Csv, RaggedRowAndMissingColumnAndMissingFile) {
  const std::string ragged = TempFile("ragged.csv", "t,x\n0,1\n0.001\n");
  try {
    ReadCsv(ragged);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  const CsvTable t = ReadCsv(TempFile("ok.csv", "t,x\n0,1\n"));
  EXPECT_THROW(t.column("h1"), InputError);
  EXPECT_THROW(ReadCsv("/nonexistent/trace.csv"), InputError);
  EXPECT_THROW(ReadCsv(TempFile("empty.csv", "")), InputError);
}

TEST(Json, SyntaxErrorNamesTheLine) {
  const std::string path = TempFile("bad.json", "{\n  \"a\": 1,\n  \"b\": ,\n}\n");
  try {
    ReadJson(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
}

}  // namespace
}  // namespace stonewalk
