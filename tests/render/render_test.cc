// Render tests: frames of a known scene against golden images (SSIM), scene changes
// that must fail the comparison, the video file as OpenCV decodes it, the touchdown
// strip, the chase camera's filter, bad run directories and the snapshot command.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/camera.h"
#include "render/frame_renderer.h"
#include "render/replay.h"
#include "render/run_files.h"
#include "render/run_media.h"
#include "tests/render/render_fixture.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// Per process, so that tests run in parallel (ctest -j) do not share files.
fs::path ProcessDir() {
  return fs::temp_directory_path() / ("stonewalk_render_test_" + std::to_string(getpid()));
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = ProcessDir() / name;
  fs::remove_all(dir);
  return dir;
}

// Runs the stonewalk binary; returns its exit status.
int Stonewalk(const std::string& args) {
  const char* bin = std::getenv("STONEWALK_BIN");
  EXPECT_NE(bin, nullptr);
  if (bin == nullptr) return -1;
  const int raw = std::system((std::string(bin) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The fixture runs of seeds 1 and 2, written and loaded once per process.
class RenderTest : public ::testing::Test {
 protected:
  static void TearDownTestSuite() {
    seed1_.reset();
    seed2_.reset();
    fs::remove_all(ProcessDir());
  }

  static const RunFiles& Seed1() { return Fixture(1, seed1_); }
  static const RunFiles& Seed2() { return Fixture(2, seed2_); }
  static std::string FixtureDir(int seed) {
    Fixture(seed, seed == 1 ? seed1_ : seed2_);
    return (ProcessDir() / ("seed" + std::to_string(seed))).string();
  }

 private:
  static const RunFiles& Fixture(int seed, std::unique_ptr<RunFiles>& loaded) {
    if (!loaded) {
      const fs::path dir = TempDir("seed" + std::to_string(seed));
      testing::FixtureSpec spec;
      spec.seed = static_cast<std::uint64_t>(seed);
      testing::WriteFixtureRun(dir.string(), spec);
      loaded = std::make_unique<RunFiles>(LoadRun(dir.string()));
    }
    return *loaded;
  }

  static inline std::unique_ptr<RunFiles> seed1_;
  static inline std::unique_ptr<RunFiles> seed2_;
};

// Number of distinct robot silhouettes along the image's x axis: maximal runs of
// columns holding robot pixels (pose_index >= 0), ignoring runs narrower than
// min_width pixels.
int SilhouettesAlongX(const cv::Mat& pose_index, int min_width) {
  cv::Mat robot = pose_index >= 0;
  cv::Mat columns;
  cv::reduce(robot, columns, 0, cv::REDUCE_MAX);
  int count = 0;
  int run = 0;
  for (int x = 0; x <= columns.cols; ++x) {
    const bool on = x < columns.cols && columns.at<unsigned char>(0, x) > 0;
    if (on) {
      ++run;
      continue;
    }
    if (run >= min_width) ++count;
    run = 0;
  }
  return count;
}

double GreyStdDev(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  return stddev[0];
}

TEST_F(RenderTest, FrameShowsTheRobotAndTheStones) {
  const RunFiles& run = Seed1();
  FrameRenderer renderer(run.model.get(), 320, 180);
  ChaseCamera chase;
  DataPtr data = MakeData(run.model.get());
  std::copy_n(run.trace.qpos_row(0), run.model->nq, data->qpos);
  mj_forward(run.model.get(), data.get());
  chase.Reset({data->xpos[3], data->xpos[4], data->xpos[5]});
  renderer.UpdateScene(data.get(), chase.camera());
  const cv::Mat image = renderer.Render();
  ASSERT_EQ(image.cols, 320);
  ASSERT_EQ(image.rows, 180);
  EXPECT_GT(GreyStdDev(image), 10.0);

  // Segmentation: the robot (pelvis subtree) and stone_0 both cover part of the frame.
  const cv::Mat ids = renderer.RenderGeomIds();
  const int pelvis = mj_name2id(run.model.get(), mjOBJ_BODY, "pelvis");
  const int stone = mj_name2id(run.model.get(), mjOBJ_GEOM, "stone_0");
  ASSERT_GE(stone, 0);
  int robot_pixels = 0;
  int stone_pixels = 0;
  for (int r = 0; r < ids.rows; ++r) {
    for (int c = 0; c < ids.cols; ++c) {
      const int id = ids.at<int>(r, c);
      if (id < 0) continue;
      if (run.model->body_rootid[run.model->geom_bodyid[id]] == pelvis) ++robot_pixels;
      if (id == stone) ++stone_pixels;
    }
  }
  EXPECT_GT(robot_pixels, static_cast<int>(0.01 * ids.total()));
  EXPECT_GT(stone_pixels, 50);
}

TEST_F(RenderTest, SnapshotsMatchTheirGoldenImages) {
  const RunFiles& run = Seed1();
  const std::vector<GoldenImage> goldens = LoadGoldenImages(testing::GoldenSnapshotDir());
  ASSERT_GE(goldens.size(), 3u);
  const fs::path out = TempDir("golden_report");
  const SnapshotComparison comparison = CompareSnapshots(run, goldens, out.string());
  ASSERT_EQ(comparison.frames.size(), goldens.size());
  for (size_t i = 0; i < goldens.size(); ++i) {
    EXPECT_EQ(goldens[i].image.size(), cv::Size(320, 180)) << goldens[i].path;
    EXPECT_GT(GreyStdDev(goldens[i].image), 10.0) << goldens[i].path;
    EXPECT_GE(comparison.frames[i].ssim, 0.99) << comparison.frames[i].name;
    EXPECT_TRUE(comparison.frames[i].passed) << comparison.frames[i].name;
  }
  EXPECT_TRUE(comparison.passed) << "see " << (out / "index.html").string();
}

TEST_F(RenderTest, AnotherSeedFailsTheComparison) {
  const RunFiles& run = Seed2();
  const std::vector<GoldenImage> goldens = LoadGoldenImages(testing::GoldenSnapshotDir());
  const fs::path out = TempDir("seed2_report");
  const SnapshotComparison comparison = CompareSnapshots(run, goldens, out.string());
  EXPECT_FALSE(comparison.passed);
  // Every mismatch has its diff image and side-by-side page.
  int mismatches = 0;
  for (const FrameComparison& frame : comparison.frames) {
    if (frame.passed) continue;
    ++mismatches;
    EXPECT_TRUE(fs::exists(frame.diff_png)) << frame.diff_png;
    EXPECT_TRUE(fs::exists(frame.html)) << frame.html;
  }
  EXPECT_GT(mismatches, 0);
  EXPECT_TRUE(fs::exists(out / "index.html"));
}

TEST_F(RenderTest, MovedCameraFailsTheComparison) {
  const RunFiles& run = Seed1();
  const std::vector<GoldenImage> goldens = LoadGoldenImages(testing::GoldenSnapshotDir());
  const GoldenImage& golden = goldens.front();
  SnapshotOptions options;
  options.width = golden.image.cols;
  options.height = golden.image.rows;
  options.camera.azimuth_deg += 8.0;
  const cv::Mat moved = RenderSnapshots(run, {golden.time}, options).front();
  const FrameComparison comparison = CompareImages(moved, golden.image, CompareThresholds{});
  EXPECT_FALSE(comparison.passed);
  EXPECT_LT(comparison.ssim, 0.99);
}

TEST_F(RenderTest, RecolouredStoneFailsTheComparison) {
  RunFiles run = LoadRun(FixtureDir(1));
  const std::vector<GoldenImage> goldens = LoadGoldenImages(testing::GoldenSnapshotDir());
  const GoldenImage& golden = goldens.front();
  // stone_0 (the next stone in the first frame) turns red.
  mjModel* m = run.model.get();
  const int stone = mj_name2id(m, mjOBJ_GEOM, "stone_0");
  ASSERT_GE(stone, 0);
  const float red[4] = {0.9f, 0.1f, 0.1f, 1.0f};
  const int material = m->geom_matid[stone];
  for (int i = 0; i < 4; ++i) {
    m->geom_rgba[4 * stone + i] = red[i];
    if (material >= 0) m->mat_rgba[4 * material + i] = red[i];
  }
  SnapshotOptions options;
  options.width = golden.image.cols;
  options.height = golden.image.rows;
  const cv::Mat recoloured = RenderSnapshots(run, {golden.time}, options).front();
  const FrameComparison comparison = CompareImages(recoloured, golden.image, CompareThresholds{});
  EXPECT_FALSE(comparison.passed);
}

TEST_F(RenderTest, EqualInputsGiveEqualPixels) {
  const RunFiles& run = Seed1();
  SnapshotOptions options;
  options.width = 160;
  options.height = 90;
  const std::vector<cv::Mat> a = RenderSnapshots(run, {0.5, 1.2}, options);
  const std::vector<cv::Mat> b = RenderSnapshots(run, {0.5, 1.2}, options);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("snapshot " + std::to_string(i));
    ASSERT_EQ(a[i].size(), cv::Size(160, 90));
    ASSERT_EQ(b[i].size(), a[i].size());
    ASSERT_EQ(b[i].type(), a[i].type());
    // A picture, not a blank frame: its pixels are not all of one colour.
    cv::Mat grey;
    cv::cvtColor(a[i], grey, cv::COLOR_BGR2GRAY);
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(grey, &lo, &hi);
    EXPECT_GT(hi - lo, 50.0);
    cv::Mat diff;
    cv::absdiff(a[i], b[i], diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
  }
  // Two different times give different pictures (the robot moved).
  cv::Mat moved;
  cv::absdiff(a[0], a[1], moved);
  EXPECT_GT(cv::countNonZero(moved.reshape(1)), 0);
}

TEST_F(RenderTest, VideoDecodesWithTheExpectedFramesSizeAndRate) {
  const RunFiles& run = Seed1();
  const fs::path dir = TempDir("video");
  fs::create_directories(dir);
  const std::string path = (dir / "video.mp4").string();
  VideoOptions options;
  options.width = 192;
  options.height = 108;
  options.fps = 25.0;
  int last_done = 0;
  int calls = 0;
  options.progress = [&](int done, int total) {
    EXPECT_EQ(done, last_done + 1);
    EXPECT_EQ(total, 50);
    last_done = done;
    ++calls;
  };
  const VideoSummary summary = RenderVideo(run, path, options);
  // T = 2 s of trace at 25 fps.
  EXPECT_EQ(summary.frames, static_cast<int>(std::lround(run.duration() * 25.0)));
  EXPECT_EQ(summary.frames, 50);
  EXPECT_EQ(calls, 50);
  EXPECT_EQ(summary.fourcc, "avc1");

  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 192);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 108);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 25.0, 1e-6);
  const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  const std::string codec = {
      static_cast<char>(fourcc & 0xff), static_cast<char>((fourcc >> 8) & 0xff),
      static_cast<char>((fourcc >> 16) & 0xff), static_cast<char>((fourcc >> 24) & 0xff)};
  EXPECT_TRUE(codec == "avc1" || codec == "h264") << codec;
  int decoded = 0;
  double first_std = 0.0;
  cv::Mat frame;
  while (capture.read(frame)) {
    if (decoded == 0) first_std = GreyStdDev(frame);
    ++decoded;
  }
  EXPECT_EQ(decoded, 50);
  EXPECT_GT(first_std, 10.0);
}

TEST_F(RenderTest, RunVideoUsesTheRecordedFormat) {
  // WriteRunVideo (what `stonewalk run` calls) takes size and rate from run.json.
  const fs::path dir = TempDir("small_format");
  testing::FixtureSpec spec;
  spec.width = 128;
  spec.height = 72;
  spec.fps = 15.0;
  spec.duration = 1.0;
  testing::WriteFixtureRun(dir.string(), spec);
  const std::string path = (dir / "video.mp4").string();
  WriteRunVideo(dir.string(), path);
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 128);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 72);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 15.0, 1e-6);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_COUNT), 15);
}

TEST_F(RenderTest, StripHoldsOnePosePerTouchdown) {
  // Fast enough that consecutive touchdown poses do not overlap from the side.
  const fs::path dir = TempDir("strip");
  testing::FixtureSpec spec;
  spec.speed = 1.2;
  spec.duration = 2.0;
  spec.phase = 0.5;
  const int touchdowns = testing::WriteFixtureRun(dir.string(), spec);
  ASSERT_EQ(touchdowns, 4);
  const RunFiles run = LoadRun(dir.string());
  ASSERT_EQ(run.touchdowns.size(), 4u);
  StripOptions options;
  options.height = 160;
  const StripImage strip = ComposeStrip(run, options);
  EXPECT_GT(GreyStdDev(strip.image), 10.0);
  EXPECT_GT(strip.image.cols, strip.image.rows);
  ASSERT_EQ(strip.pose_pixels.size(), 4u);
  for (int pixels : strip.pose_pixels) EXPECT_GT(pixels, 100);
  EXPECT_EQ(SilhouettesAlongX(strip.pose_index, 3), touchdowns);
  // Every pose is still visible in the final composition.
  for (int i = 0; i < touchdowns; ++i) EXPECT_GT(cv::countNonZero(strip.pose_index == i), 100);

  // The file written for `stonewalk run` is the same picture.
  const std::string png = (dir / "strip.png").string();
  WriteStrip(dir.string(), png);
  EXPECT_FALSE(cv::imread(png).empty());
}

TEST_F(RenderTest, StripWithoutTouchdownsShowsNoRobot) {
  const fs::path dir = TempDir("strip_none");
  testing::FixtureSpec spec;
  spec.duration = 0.4;  // shorter than one phase: no touchdown
  ASSERT_EQ(testing::WriteFixtureRun(dir.string(), spec), 0);
  StripOptions options;
  options.height = 120;
  const StripImage strip = ComposeStrip(LoadRun(dir.string()), options);
  EXPECT_TRUE(strip.pose_pixels.empty());
  EXPECT_EQ(cv::countNonZero(strip.pose_index >= 0), 0);
  EXPECT_GT(GreyStdDev(strip.image), 5.0);  // the stones are there
}

TEST(ChaseCamera, FollowsAStepWithoutOvershoot) {
  ChaseCamera chase;
  chase.Reset({0.0, 0.0, 1.0});
  const Vec3 target = {1.0, 0.0, 1.0};
  double previous = 0.0;
  for (int i = 0; i < 300; ++i) {
    chase.Update(target, 1.0 / 30.0);
    EXPECT_GE(chase.position()[0], previous - 1e-12);  // monotone
    EXPECT_LE(chase.position()[0], 1.0 + 1e-12);       // never past the pelvis
    previous = chase.position()[0];
  }
  EXPECT_NEAR(chase.position()[0], 1.0, 1e-6);
  EXPECT_NEAR(chase.position()[2], 1.0, 1e-12);
}

TEST(ChaseCamera, ExactFilterDoesNotDependOnTheFrameRate) {
  // The closed-form update composes: 30 steps of 1/30 s equal one step of 1 s.
  ChaseCamera fine;
  ChaseCamera coarse;
  fine.Reset({0.0, 0.0, 0.0});
  coarse.Reset({0.0, 0.0, 0.0});
  const Vec3 target = {0.6, -0.2, 1.0};
  for (int i = 0; i < 30; ++i) fine.Update(target, 1.0 / 30.0);
  coarse.Update(target, 1.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(fine.position()[k], coarse.position()[k], 1e-12);
    EXPECT_NEAR(fine.velocity()[k], coarse.velocity()[k], 1e-12);
  }
}

TEST(ChaseCamera, LagsBehindAConstantVelocityByTwoOverOmega) {
  // A critically damped filter tracking a ramp settles at a lag of v * 2 / omega.
  ChaseCameraSettings settings;
  ChaseCamera chase(settings);
  chase.Reset({0.0, 0.0, 0.0});
  const double v = 0.6;
  double t = 0.0;
  for (int i = 0; i < 600; ++i) {
    t += 1.0 / 60.0;
    chase.Update({v * t, 0.0, 0.0}, 1.0 / 60.0);
  }
  EXPECT_NEAR(v * t - chase.position()[0], 2.0 * v / settings.omega, 0.02);
}

TEST_F(RenderTest, InactiveBarriersMayBeEmpty) {
  const fs::path dir = TempDir("empty_barriers");
  testing::FixtureSpec spec;
  spec.duration = 0.2;
  testing::WriteFixtureRun(dir.string(), spec);
  // Blank h1..h4 on every row.
  std::ifstream in(dir / "trace.csv");
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  for (size_t start = 0, end; start <= header.size(); start = end + 1) {
    end = header.find(',', start);
    if (end == std::string::npos) end = header.size();
    columns.push_back(header.substr(start, end - start));
  }
  std::string text = header + "\n";
  for (std::string line; std::getline(in, line);) {
    size_t start = 0;
    for (size_t c = 0; c < columns.size(); ++c) {
      size_t end = line.find(',', start);
      if (end == std::string::npos) end = line.size();
      const bool barrier = columns[c].size() == 2 && columns[c][0] == 'h';
      text += (c ? "," : "") + (barrier ? std::string() : line.substr(start, end - start));
      start = end + 1;
    }
    text += "\n";
  }
  in.close();
  std::ofstream(dir / "trace.csv") << text;
  const RunFiles run = LoadRun(dir.string());
  for (const auto& row : run.trace.barriers) {
    for (double h : row) EXPECT_TRUE(std::isnan(h));
  }
}

TEST_F(RenderTest, BadRunDirectoryNamesTheFile) {
  const fs::path dir = TempDir("bad");
  fs::create_directories(dir);
  for (const char* file : {"scene.xml", "stones.json", "steps.csv", "run.json"}) {
    fs::copy_file(fs::path(FixtureDir(1)) / file, dir / file);
  }
  try {
    LoadRun(dir.string());
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("trace.csv"), std::string::npos) << error.what();
  }
  // Through the command line: exit 2, nothing written.
  const fs::path out = TempDir("bad_out");
  EXPECT_EQ(Stonewalk("snapshot " + dir.string() + " --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Stonewalk("render " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / "video.mp4"));
  EXPECT_EQ(Stonewalk("snapshot " + FixtureDir(1) + " --compare " + dir.string() + " --out " +
                      out.string()),
            2);  // no golden PNG there
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RenderTest, SnapshotCommandExitsOneOnAMismatch) {
  const std::string golden = testing::GoldenSnapshotDir();
  const fs::path same = TempDir("cli_same");
  EXPECT_EQ(
      Stonewalk("snapshot " + FixtureDir(1) + " --compare " + golden + " --out " + same.string()),
      0);
  EXPECT_TRUE(fs::exists(same / "index.html"));
  const fs::path other = TempDir("cli_other");
  EXPECT_EQ(
      Stonewalk("snapshot " + FixtureDir(2) + " --compare " + golden + " --out " + other.string()),
      1);
  bool has_diff = false;
  for (const auto& entry : fs::directory_iterator(other)) {
    has_diff = has_diff || entry.path().string().find("_diff.png") != std::string::npos;
  }
  EXPECT_TRUE(has_diff);
}

}  // namespace
}  // namespace stonewalk
