#include "core/csv.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "core/error.h"
#include "core/json_file.h"
#include "support/scratch.h"

namespace stonewalk {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto path = test::ScratchPath("core-" + name);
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

// The writer's digits are printf's %.9g (files stay byte-identical to those written
// with fprintf) and AsWritten is what a reader parses back, over random bit patterns
// (normal, subnormal, huge, tiny) and the values a trace holds.
TEST(Csv, WriterDigitsArePrintfsAndAsWrittenIsWhatTheReaderGets) {
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.001,
                                0.1,
                                0.5,
                                1e-5,
                                123456789.5,
                                987654321.5,
                                1e21,
                                5e-324,
                                2.2250738585072014e-308,
                                1.7976931348623157e308,
                                0.9999999995,
                                9.9999999950000004};
  std::mt19937_64 bits(12345);
  while (values.size() < 20000) {
    const std::uint64_t b = bits();
    double v;
    std::memcpy(&v, &b, sizeof(v));
    if (std::isfinite(v)) values.push_back(v);
    std::uniform_real_distribution<double> trace_like(-3.0, 3.0);
    values.push_back(trace_like(bits));
  }
  const std::string path = TempFile("digits.csv", "");
  {
    CsvWriter w(path, {"x"});
    for (double v : values) {
      w.field(v);
      w.end_row();
    }
    w.close();
  }
  std::string expected = "x\n";
  for (double v : values) {
    char text[40];
    std::snprintf(text, sizeof(text), "%.9g\n", v);
    expected += text;
  }
  std::ifstream in(path, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(written, expected);
  const CsvTable t = ReadCsv(path);
  for (size_t r = 0; r < values.size(); ++r) {
    const double read = t.number(r, 0);
    const double as_written = AsWritten(values[r]);
    ASSERT_EQ(std::memcmp(&read, &as_written, sizeof(double)), 0) << values[r];
  }
  EXPECT_TRUE(std::isnan(AsWritten(std::nan(""))));
  EXPECT_EQ(AsWritten(-HUGE_VAL), -HUGE_VAL);
}

// A full disk: /dev/full takes the open and fails every write with ENOSPC.
TEST(Csv, WriterOnAFullDiskThrowsWithTheSystemsReason) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  CsvWriter w("/dev/full", {"x"});
  for (int i = 0; i < 10000; ++i) {  // past stdio's buffer
    w.field(static_cast<double>(i));
    w.end_row();
  }
  try {
    w.close();
    FAIL() << "close() did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write /dev/full: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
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
