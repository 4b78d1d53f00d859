// The paper's plots of one run (Nguyen et al., CDC 2016, Figs. 7-13) plus placement,
// QP-timing and CLF plots, drawn headless with MathGL. Each figure is a function of a
// FigureData (plain vectors extracted from the run's files) and an output path stem;
// it writes <stem>.svg and <stem>.png. Time plots mark every touchdown with a
// vertical line, so step boundaries line up across figures. The plots of a figure set
// share one MathGL graph (its font loads once), so draw them from one thread at a time.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace stonewalk {

// One touchdown against its window (steps.csv, metres). Lengths and widths are
// measured from the stance foot; the window is target ± tolerance (eq. 37).
struct Placement {
  int step = 0;
  bool left_foot = true;
  double target_length = 0;
  double target_width = 0;
  double length = 0;
  double width = 0;
  double tolerance = 0.025;  // from the step's stone in stones.json
};

// Per-tick series share `time`; all have its length.
struct FigureData {
  std::vector<double> time;                    // s
  std::array<std::vector<double>, 4> barrier;  // h1..h4, m (eqs. 26-36)
  std::vector<double> torque_norm;             // ||u||, N m
  std::vector<double> left_hip_pitch;          // qpos12, rad
  std::vector<double> left_knee_pitch;         // qpos13, rad
  std::vector<double> left_ankle_pitch;        // qpos14, rad
  std::vector<double> left_knee_rate;          // qvel12, rad/s
  std::vector<double> right_knee_pitch;        // qpos20, rad
  std::vector<double> right_knee_rate;         // qvel19, rad/s
  std::vector<double> hip_velocity;            // qvel0, m/s
  double desired_velocity = 0.6;               // vd, m/s
  std::vector<double> clf_value;               // V (eq. 7)
  std::vector<double> clf_relaxation;          // delta (eq. 10)
  std::vector<double> qp_solve_us;             // qp_us of ticks that solved a QP
  std::vector<double> qp_solve_time;           // their times, s
  std::vector<double> touchdown_times;         // s, from steps.csv
  std::vector<Placement> placements;           // one per touchdown
  std::vector<double> length_error;            // m, x offset from the target, per touchdown
  std::vector<double> width_error;             // m, y offset from the target, per touchdown
};

// Colours of the drawn series (SVG stroke colours), fixed so a figure can be read
// back: h1..h4, the zero line and the step boundaries.
inline constexpr std::array<const char*, 4> kBarrierColors = {"#0072b2", "#d55e00", "#009e73",
                                                              "#cc79a7"};
inline constexpr const char* kZeroLineColor = "#222222";  // not the frame's black
inline constexpr const char* kGridColor = "#dddddd";      // the grid's outline is the frame
inline constexpr const char* kStepLineColor = "#999999";
inline constexpr const char* kWindowColor = "#0072b2";
inline constexpr const char* kTouchdownColor = "#d55e00";

// What a panel's frame stands for: its left and right edges are x_lo and x_hi, its
// bottom and top edges y_lo and y_hi, in the units the axes are labelled in.
struct PanelRange {
  double x_lo = 0;
  double x_hi = 1;
  double y_lo = 0;
  double y_hi = 1;
};

// Each plot writes <stem>.svg and <stem>.png and returns its panels' ranges, top
// to bottom, so a reader of the SVG can map drawn coordinates back to values.
using PlotFunction = std::vector<PanelRange> (*)(const FigureData&, const std::string&);

std::vector<PanelRange> PlotBarriers(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotTorqueNorm(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotLeftLegJoints(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotHipVelocity(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotKneePhase(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotPlacement(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotPlacementErrorHistogram(const FigureData& data,
                                                    const std::string& stem);
std::vector<PanelRange> PlotQpTimes(const FigureData& data, const std::string& stem);
std::vector<PanelRange> PlotClf(const FigureData& data, const std::string& stem);

struct FigureSpec {
  const char* name;     // file stem inside figures/
  const char* caption;  // one line for the report
  PlotFunction plot;
};

// The figure set of a report, in display order.
const std::vector<FigureSpec>& FigureSet();

// Writes every figure of FigureSet() into `dir` (which must exist).
void WriteFigures(const FigureData& data, const std::string& dir);

}  // namespace stonewalk
