#include "report/figures.h"

#include <mgl2/mgl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "core/interrupt.h"
#include "core/statistics.h"
#include "report/mathgl_output.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 1200;
constexpr int kHeight = 720;
constexpr int kTwoPanelHeight = 960;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kCm = 100.0;

struct Range {
  double lo = 0;
  double hi = 1;
};

// "#0072b2" -> MathGL's "{x0072B2}" colour spec (MathGL misreads lower-case hex),
// followed by line/marker style.
std::string Pen(const char* hex, const std::string& style = "") {
  std::string digits(hex + 1);
  for (char& c : digits) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return "{x" + digits + "}" + style;
}

mglData ToData(const std::vector<double>& values, double scale = 1.0) {
  mglData data(static_cast<long>(std::max<size_t>(values.size(), 1)));
  for (size_t i = 0; i < values.size(); ++i) data.a[i] = values[i] * scale;
  if (values.empty()) data.a[0] = kNaN;
  return data;
}

bool AnyFinite(std::initializer_list<const std::vector<double>*> series) {
  for (const auto* values : series) {
    if (std::isfinite(FiniteMin(*values))) return true;
  }
  return false;
}

// The finite span of the given series (each scaled), stretched to contain
// `include`, padded by 5% on each side. A degenerate span widens to ±1 or ±10%.
Range SpanOf(const std::vector<const std::vector<double>*>& series, double scale = 1.0,
             std::initializer_list<double> include = {}) {
  double lo = kNaN;
  double hi = kNaN;
  auto stretch = [&](double value) {
    if (!std::isfinite(value)) return;
    lo = std::isfinite(lo) ? std::min(lo, value) : value;
    hi = std::isfinite(hi) ? std::max(hi, value) : value;
  };
  for (const auto* values : series) {
    stretch(FiniteMin(*values) * scale);
    stretch(FiniteMax(*values) * scale);
  }
  for (double value : include) stretch(value);
  if (!std::isfinite(lo)) return {-1, 1};
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double half = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    return {lo - half, hi + half};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

Range TimeSpan(const FigureData& data) {
  const double first = FiniteMin(data.time);
  const double last = FiniteMax(data.time);
  if (!std::isfinite(first) || !(last > first)) return {0, 1};
  return {first, last};
}

// Room above the data for a legend box of `entries` lines in one of `panels`
// stacked panels, so the legend does not hide the curves.
Range WithLegendRoom(Range y, int entries, int panels) {
  const double share = (panels == 1 ? 0.062 : 0.07) * entries + 0.05;
  return {y.lo, y.hi + share / (1 - share) * (y.hi - y.lo)};
}

std::unique_ptr<mglGraph> NewGraph() {
  mgl_set_num_thr(1);
  return std::make_unique<mglGraph>(0, kWidth, kHeight);
}

// Creating an mglGraph loads its font (about 0.2 s of CPU), so the figures of one
// WriteFigures share one graph, reset, resized and cleared for each figure. It goes
// when they are written: with its canvas it holds about 60 MB, which a process writing
// several reports (the demo) would otherwise keep.
class FigureSetGraph {
 public:
  FigureSetGraph() : graph_(NewGraph()) { current_ = graph_.get(); }
  ~FigureSetGraph() { current_ = nullptr; }
  FigureSetGraph(const FigureSetGraph&) = delete;
  FigureSetGraph& operator=(const FigureSetGraph&) = delete;

  // The graph of the figure set being written, or null.
  static mglGraph* current() { return current_; }

 private:
  static inline mglGraph* current_ = nullptr;
  SingleThreadedOpenMp single_thread_;  // before graph_, as in Canvas
  std::unique_ptr<mglGraph> graph_;
};

// One figure on the figure set's graph (a plot drawn alone makes its own); Save()
// writes <stem>.svg and <stem>.png (opaque white).
class Canvas {
 public:
  explicit Canvas(int height = kHeight)
      : own_graph_(FigureSetGraph::current() ? nullptr : NewGraph()),
        graph_(own_graph_ ? *own_graph_ : *FigureSetGraph::current()) {
    graph_.DefaultPlotParam();
    graph_.SetSize(kWidth, height);
    graph_.Clf();
    graph_.ClearLegend();
    // MathGL scales text with the panel; stacked panels need a larger base size.
    graph_.SetFontSizePT(height > kHeight ? 9.5 : 7.5);
    graph_.SetTickLen(0.02);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  mglGraph& graph() { return graph_; }

  void Save(const std::string& stem) { SaveMathGlFigure(graph_, stem); }

 private:
  SingleThreadedOpenMp single_thread_;  // before the graphs: set before any drawing
  std::unique_ptr<mglGraph> own_graph_;
  mglGraph& graph_;
};

// Panel `index` of `count` stacked panels: title, ranges, grid, box, axes and axis
// labels with units. Returns what the frame stands for.
PanelRange Frame(mglGraph& graph, int index, int count, const std::string& title, Range x, Range y,
                 const std::string& x_label, const std::string& y_label) {
  graph.SubPlot(1, count, index, "<_");
  graph.Title(title.c_str(), "", -1.3);
  graph.SetRanges(x.lo, x.hi, y.lo, y.hi);
  graph.SetOrigin(x.lo, y.lo);
  graph.Grid("xy", Pen(kGridColor).c_str());
  graph.Box("k", false);
  graph.Axis("xy");
  graph.Label('x', x_label.c_str(), 0);
  graph.Label('y', y_label.c_str(), 0);
  return {x.lo, x.hi, y.lo, y.hi};
}

void VerticalLine(mglGraph& graph, double x, Range y, const std::string& pen) {
  graph.Line(mglPoint(x, y.lo), mglPoint(x, y.hi), pen.c_str());
}

void HorizontalLine(mglGraph& graph, double y, Range x, const std::string& pen) {
  graph.Line(mglPoint(x.lo, y), mglPoint(x.hi, y), pen.c_str());
}

// Touchdowns (steps.csv) as dashed verticals: the step boundaries.
void StepBoundaries(mglGraph& graph, const FigureData& data, Range x, Range y) {
  const std::string pen = Pen(kStepLineColor, ";1");
  bool first = true;
  for (double t : data.touchdown_times) {
    if (!(t >= x.lo && t <= x.hi)) continue;
    VerticalLine(graph, t, y, pen);
    if (first) graph.AddLegend("touchdown (step boundary)", pen.c_str());
    first = false;
  }
}

void Series(mglGraph& graph, const std::vector<double>& x, const std::vector<double>& y,
            const std::string& pen, const std::string& legend, double y_scale = 1.0) {
  if (!x.empty()) graph.Plot(ToData(x), ToData(y, y_scale), pen.c_str());
  graph.AddLegend(legend.c_str(), pen.c_str());
}

void NoDataNote(mglGraph& graph, Range x, Range y, bool has_data) {
  if (has_data) return;
  graph.Puts(mglPoint(0.5 * (x.lo + x.hi), 0.5 * (y.lo + y.hi)), "no data in this run", ":C", -1.6);
}

// Legend in a box at the panel's top right; cleared for the next panel.
void BoxedLegend(mglGraph& graph) {
  graph.Legend(3, "#", "size -1.1");
  graph.ClearLegend();
}

struct TimeSeries {
  const std::vector<double>* values;
  const char* color;
  std::string legend;
};

// Several series against time with step boundaries; `scale` converts the stored
// unit to the plotted one, `include` are values the y range must show (e.g. 0).
// `extra_legends` counts the legend lines the caller adds after the series.
PanelRange TimePanel(mglGraph& graph, int index, int count, const FigureData& data,
                     const std::string& title, const std::string& y_label,
                     const std::vector<TimeSeries>& series, double scale,
                     std::initializer_list<double> include, int extra_legends = 0) {
  const Range x = TimeSpan(data);
  std::vector<const std::vector<double>*> all;
  bool has_data = false;
  for (const auto& s : series) {
    all.push_back(s.values);
    has_data = has_data || AnyFinite({s.values});
  }
  const int legends =
      static_cast<int>(series.size()) + extra_legends + (data.touchdown_times.empty() ? 0 : 1);
  const Range y = WithLegendRoom(SpanOf(all, scale, include), legends, count);
  const PanelRange range = Frame(graph, index, count, title, x, y, "time t (s)", y_label);
  StepBoundaries(graph, data, x, y);
  for (const auto& s : series) {
    Series(graph, data.time, *s.values, Pen(s.color, "-2"), s.legend, scale);
  }
  NoDataNote(graph, x, y, has_data);
  return range;
}

std::string FormatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// The tick nearest to time t (the trace is sorted by time).
size_t NearestTick(const std::vector<double>& time, double t) {
  const auto after = std::lower_bound(time.begin(), time.end(), t);
  if (after == time.begin()) return 0;
  if (after == time.end()) return time.size() - 1;
  const auto before = after - 1;
  return static_cast<size_t>((t - *before <= *after - t ? before : after) - time.begin());
}

}  // namespace

std::vector<PanelRange> PlotBarriers(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  const char* names[] = {"h_1: inside O_1 (l_{max})", "h_2: outside O_2 (l_{min})",
                         "h_3: inside O_3 (w_{max})", "h_4: outside O_4 (w_{min})"};
  std::vector<TimeSeries> series;
  for (int i = 0; i < 4; ++i) series.push_back({&data.barrier[i], kBarrierColors[i], names[i]});
  const PanelRange range =
      TimePanel(graph, 0, 1, data, "Step-length and step-width barriers h_i \\ge 0 (eqs. 26-36)",
                "barrier h_i (cm)", series, kCm, {0.0}, 1);
  HorizontalLine(graph, 0.0, {range.x_lo, range.x_hi}, Pen(kZeroLineColor, "-2"));
  graph.AddLegend("h = 0", Pen(kZeroLineColor, "-2").c_str());
  BoxedLegend(graph);
  canvas.Save(stem);
  return {range};
}

std::vector<PanelRange> PlotTorqueNorm(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  const PanelRange range = TimePanel(
      canvas.graph(), 0, 1, data, "Torque norm \\parallel u\\parallel  (Fig. 10)",
      "\\parallel u\\parallel  (N m)",
      {{&data.torque_norm, "#0072b2", "\\parallel u\\parallel  over the 15 motors"}}, 1.0, {0.0});
  BoxedLegend(canvas.graph());
  canvas.Save(stem);
  return {range};
}

std::vector<PanelRange> PlotLeftLegJoints(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  const PanelRange range =
      TimePanel(canvas.graph(), 0, 1, data, "Left leg joint angles (Fig. 11)", "joint angle (rad)",
                {{&data.left_hip_pitch, "#0072b2", "hip pitch (qpos_{12})"},
                 {&data.left_knee_pitch, "#d55e00", "knee pitch (qpos_{13})"},
                 {&data.left_ankle_pitch, "#009e73", "ankle pitch (qpos_{14})"}},
                1.0, {});
  BoxedLegend(canvas.graph());
  canvas.Save(stem);
  return {range};
}

std::vector<PanelRange> PlotHipVelocity(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  const PanelRange range =
      TimePanel(graph, 0, 1, data, "Forward hip velocity against v_d (Fig. 12)", "velocity (m/s)",
                {{&data.hip_velocity, "#0072b2", "pelvis forward velocity (qvel_0)"}}, 1.0,
                {0.0, data.desired_velocity}, 1);
  const std::string pen = Pen("#d55e00", "|2");
  HorizontalLine(graph, data.desired_velocity, {range.x_lo, range.x_hi}, pen);
  graph.AddLegend(("v_d = " + FormatNumber("%.2f", data.desired_velocity) + " m/s").c_str(),
                  pen.c_str());
  BoxedLegend(graph);
  canvas.Save(stem);
  return {range};
}

std::vector<PanelRange> PlotKneePhase(const FigureData& data, const std::string& stem) {
  Canvas canvas(kTwoPanelHeight);
  mglGraph& graph = canvas.graph();
  const Range angle = SpanOf({&data.left_knee_pitch, &data.right_knee_pitch});
  const Range rate = WithLegendRoom(SpanOf({&data.left_knee_rate, &data.right_knee_rate}), 2, 2);
  struct Side {
    const char* title;
    const std::vector<double>* angle;
    const std::vector<double>* rate;
    const char* color;
    const char* legend;
  };
  const Side sides[] = {{"Left knee pitch phase portrait (Fig. 13)", &data.left_knee_pitch,
                         &data.left_knee_rate, "#0072b2", "left knee (qpos_{13}, qvel_{12})"},
                        {"Right knee pitch phase portrait (Fig. 13)", &data.right_knee_pitch,
                         &data.right_knee_rate, "#d55e00", "right knee (qpos_{20}, qvel_{19})"}};
  std::vector<PanelRange> ranges;
  for (int i = 0; i < 2; ++i) {
    const Side& side = sides[i];
    ranges.push_back(Frame(graph, i, 2, side.title, angle, rate, "knee pitch \\theta{} (rad)",
                           "\\dot{\\theta}{} (rad/s)"));
    Series(graph, *side.angle, *side.rate, Pen(side.color, "-2"), side.legend);
    // The state at each touchdown: where the impact map (eq. 3) resets the orbit.
    std::vector<double> touch_angle;
    std::vector<double> touch_rate;
    for (double t : data.touchdown_times) {
      if (side.angle->empty()) break;
      const size_t k = NearestTick(data.time, t);
      touch_angle.push_back((*side.angle)[k]);
      touch_rate.push_back((*side.rate)[k]);
    }
    if (!touch_angle.empty()) {
      Series(graph, touch_angle, touch_rate, Pen(kStepLineColor, " #o"), "touchdown");
    }
    NoDataNote(graph, angle, rate, AnyFinite({side.angle, side.rate}));
    BoxedLegend(graph);
  }
  canvas.Save(stem);
  return ranges;
}

std::vector<PanelRange> PlotPlacement(const FigureData& data, const std::string& stem) {
  Canvas canvas(kTwoPanelHeight);
  mglGraph& graph = canvas.graph();
  struct Panel {
    const char* title;
    const char* y_label;
    double Placement::*target;
    double Placement::*achieved;
  };
  const Panel panels[] = {{"Step length: target window l_d \\pm tolerance and touchdowns",
                           "step length (cm)", &Placement::target_length, &Placement::length},
                          {"Step width: target window w_d \\pm tolerance and touchdowns",
                           "step width (cm)", &Placement::target_width, &Placement::width}};
  double first_step = 0;
  double last_step = 1;
  if (!data.placements.empty()) {
    first_step = data.placements.front().step;
    last_step = data.placements.back().step;
  }
  const Range x{first_step - 0.7, last_step + 0.7};
  std::vector<PanelRange> ranges;
  for (int i = 0; i < 2; ++i) {
    const Panel& panel = panels[i];
    std::vector<double> steps;
    std::vector<double> values;  // window edges and touchdowns, for the range
    std::vector<double> target;
    std::vector<double> achieved;
    std::vector<double> window_x;  // closed rectangles separated by NaN, one Plot call
    std::vector<double> window_y;
    for (const auto& p : data.placements) {
      const double centre = p.*panel.target * kCm;
      const double lo = centre - p.tolerance * kCm;
      const double hi = centre + p.tolerance * kCm;
      const double x0 = p.step - 0.3;
      const double x1 = p.step + 0.3;
      window_x.insert(window_x.end(), {x0, x1, x1, x0, x0, kNaN});
      window_y.insert(window_y.end(), {lo, lo, hi, hi, lo, kNaN});
      steps.push_back(p.step);
      target.push_back(centre);
      achieved.push_back(p.*panel.achieved * kCm);
      values.insert(values.end(), {lo, hi, achieved.back()});
    }
    const Range y = WithLegendRoom(SpanOf({&values}), 3, 2);
    ranges.push_back(Frame(graph, i, 2, panel.title, x, y, "step k", panel.y_label));
    Series(graph, window_x, window_y, Pen(kWindowColor, "-2"), "window \\pm tolerance");
    Series(graph, steps, target, Pen(kWindowColor, " +"), "target (stone centre)");
    Series(graph, steps, achieved, Pen(kTouchdownColor, " #o"), "achieved touchdown");
    NoDataNote(graph, x, y, !data.placements.empty());
    BoxedLegend(graph);
  }
  canvas.Save(stem);
  return ranges;
}

std::vector<PanelRange> PlotPlacementErrorHistogram(const FigureData& data,
                                                    const std::string& stem) {
  Canvas canvas(kTwoPanelHeight);
  mglGraph& graph = canvas.graph();
  const double tolerance = data.placements.empty() ? 0.025 : data.placements.front().tolerance;
  double reach = 1.4 * tolerance;
  for (const auto* errors : {&data.length_error, &data.width_error}) {
    for (double e : *errors) {
      if (std::isfinite(e)) reach = std::max(reach, 1.05 * std::abs(e));
    }
  }
  constexpr int kBins = 21;
  const double bin_width = 2 * reach / kBins;
  struct Panel {
    const char* title;
    const std::vector<double>* errors;
    const char* color;
    const char* legend;
  };
  const Panel panels[] = {{"Forward placement error (x, step length)", &data.length_error,
                           "#0072b2", "touchdowns per bin"},
                          {"Lateral placement error (y, step width)", &data.width_error, "#d55e00",
                           "touchdowns per bin"}};
  std::array<std::vector<double>, 2> counts;
  double max_count = 1;
  for (int i = 0; i < 2; ++i) {
    counts[i].assign(kBins, 0.0);
    for (double e : *panels[i].errors) {
      if (!std::isfinite(e)) continue;
      const int bin =
          std::clamp(static_cast<int>(std::floor((e + reach) / bin_width)), 0, kBins - 1);
      counts[i][static_cast<size_t>(bin)] += 1;
      max_count = std::max(max_count, counts[i][static_cast<size_t>(bin)]);
    }
  }
  std::vector<double> centres(kBins);
  for (int b = 0; b < kBins; ++b)
    centres[static_cast<size_t>(b)] = (-reach + (b + 0.5) * bin_width) * kCm;
  const Range x{-reach * kCm, reach * kCm};
  const Range y{0, std::ceil(max_count * 1.4)};
  std::vector<PanelRange> ranges;
  for (int i = 0; i < 2; ++i) {
    ranges.push_back(
        Frame(graph, i, 2, panels[i].title, x, y, "touchdown minus target (cm)", "touchdowns"));
    graph.Bars(ToData(centres), ToData(counts[i]), Pen(panels[i].color).c_str());
    graph.AddLegend(panels[i].legend, Pen(panels[i].color, "-4").c_str());
    const std::string tolerance_pen = Pen("#000000", ";2");
    for (double sign : {-1.0, 1.0}) VerticalLine(graph, sign * tolerance * kCm, y, tolerance_pen);
    graph.AddLegend(("\\pm tolerance " + FormatNumber("%.1f", tolerance * kCm) + " cm").c_str(),
                    tolerance_pen.c_str());
    NoDataNote(graph, x, y, AnyFinite({panels[i].errors}));
    BoxedLegend(graph);
  }
  canvas.Save(stem);
  return ranges;
}

std::vector<PanelRange> PlotQpTimes(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  const Range x = TimeSpan(data);
  const Range y = WithLegendRoom(SpanOf({&data.qp_solve_us}, 1.0, {0.0}), 4, 1);
  const PanelRange range = Frame(graph, 0, 1, "QP solve time per control tick", x, y, "time t (s)",
                                 "QP solve time (\\mu{}s)");
  StepBoundaries(graph, data, x, y);
  Series(graph, data.qp_solve_time, data.qp_solve_us, Pen("#0072b2", "-1"), "qp\\_us per tick");
  const double median = Percentile(data.qp_solve_us, 0.5);
  const double p99 = Percentile(data.qp_solve_us, 0.99);
  if (std::isfinite(median)) {
    HorizontalLine(graph, median, x, Pen("#009e73", "-2"));
    graph.AddLegend(("median " + FormatNumber("%.1f", median) + " \\mu{}s").c_str(),
                    Pen("#009e73", "-2").c_str());
    HorizontalLine(graph, p99, x, Pen("#d55e00", "|2"));
    graph.AddLegend(("p99 " + FormatNumber("%.1f", p99) + " \\mu{}s").c_str(),
                    Pen("#d55e00", "|2").c_str());
  }
  NoDataNote(graph, x, y, AnyFinite({&data.qp_solve_us}));
  BoxedLegend(graph);
  canvas.Save(stem);
  return {range};
}

std::vector<PanelRange> PlotClf(const FigureData& data, const std::string& stem) {
  Canvas canvas(kTwoPanelHeight);
  mglGraph& graph = canvas.graph();
  std::vector<PanelRange> ranges;
  ranges.push_back(TimePanel(graph, 0, 2, data, "Control Lyapunov function V_\\epsilon{} (eq. 7)",
                             "V_\\epsilon", {{&data.clf_value, "#0072b2", "V_\\epsilon"}}, 1.0,
                             {0.0}));
  BoxedLegend(graph);
  ranges.push_back(TimePanel(graph, 1, 2, data, "CLF relaxation \\delta{} (eq. 10)", "\\delta",
                             {{&data.clf_relaxation, "#d55e00", "\\delta"}}, 1.0, {0.0}));
  BoxedLegend(graph);
  canvas.Save(stem);
  return ranges;
}

const std::vector<FigureSpec>& FigureSet() {
  static const std::vector<FigureSpec> figures = {
      {"barriers", "Barriers h1..h4 with the zero line (paper Figs. 7-9).", PlotBarriers},
      {"torque_norm", "Torque norm ||u|| over the 15 motors (Fig. 10).", PlotTorqueNorm},
      {"left_leg_joints", "Left hip, knee and ankle pitch (Fig. 11).", PlotLeftLegJoints},
      {"hip_velocity", "Forward pelvis velocity against vd (Fig. 12).", PlotHipVelocity},
      {"knee_phase", "Knee-pitch phase portraits, left and right (Fig. 13).", PlotKneePhase},
      {"placement", "Target step length and width with their windows and the achieved touchdowns.",
       PlotPlacement},
      {"placement_error_hist", "Histograms of the forward and lateral placement errors.",
       PlotPlacementErrorHistogram},
      {"qp_times", "QP solve time per control tick with median and p99.", PlotQpTimes},
      {"clf", "CLF value V and relaxation delta (eqs. 7, 10).", PlotClf},
  };
  return figures;
}

void WriteFigures(const FigureData& data, const std::string& dir) {
  // MathGL's process-wide settings serve one figure set at a time, so runs written side
  // by side (the demo's workers) take turns here.
  static std::mutex figure_set_in_progress;
  const std::lock_guard<std::mutex> lock(figure_set_in_progress);
  const FigureSetGraph graph;
  for (const auto& figure : FigureSet()) {
    ThrowIfInterrupted();
    figure.plot(data, (fs::path(dir) / figure.name).string());
  }
}

}  // namespace stonewalk
