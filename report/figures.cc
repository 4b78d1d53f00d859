#include "report/figures.h"

#include <mgl2/mgl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <stdexcept>

#include "report/statistics.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 1200;
constexpr int kHeight = 720;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Range {
  double lo = 0;
  double hi = 1;
};

// "#0072b2" -> MathGL's "{x0072b2}" colour spec.
std::string Pen(const char* hex, const std::string& style = "") {
  return "{x" + std::string(hex + 1) + "}" + style;
}

mglData ToData(const std::vector<double>& values, double scale = 1.0) {
  mglData data(static_cast<long>(std::max<size_t>(values.size(), 1)));
  for (size_t i = 0; i < values.size(); ++i) data.a[i] = values[i] * scale;
  if (values.empty()) data.a[0] = kNaN;
  return data;
}

// The finite span of the given series (each scaled), padded by 5% on each side;
// optionally stretched to contain `include`. A degenerate span widens to ±1 or ±10%.
Range SpanOf(std::initializer_list<const std::vector<double>*> series, double scale = 1.0,
             std::initializer_list<double> include = {}) {
  double lo = kNaN;
  double hi = kNaN;
  for (const auto* values : series) {
    const double series_lo = FiniteMin(*values) * scale;
    const double series_hi = FiniteMax(*values) * scale;
    if (std::isfinite(series_lo)) lo = std::isfinite(lo) ? std::min(lo, series_lo) : series_lo;
    if (std::isfinite(series_hi)) hi = std::isfinite(hi) ? std::max(hi, series_hi) : series_hi;
  }
  for (double value : include) {
    lo = std::isfinite(lo) ? std::min(lo, value) : value;
    hi = std::isfinite(hi) ? std::max(hi, value) : value;
  }
  if (!std::isfinite(lo)) return {0, 1};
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

// One MathGL canvas; Save() writes <stem>.svg and <stem>.png (opaque white).
class Canvas {
 public:
  Canvas(int width = kWidth, int height = kHeight) : graph_(0, width, height) {
    graph_.SetFontSizePT(7.5);
    graph_.SetTickLen(0.08);
  }

  mglGraph& graph() { return graph_; }

  void Save(const std::string& stem) {
    const std::string svg = stem + ".svg";
    const std::string png = stem + ".png";
    graph_.WriteSVG(svg.c_str());
    graph_.WritePNG(png.c_str(), "", false);
    for (const auto& path : {svg, png}) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) == 0) {
        throw std::runtime_error("MathGL could not write " + path);
      }
    }
  }

 private:
  mglGraph graph_;
};

// A panel of the canvas: title, ranges, grid, box, axes and axis labels with units.
void Frame(mglGraph& graph, const std::string& title, Range x, Range y,
           const std::string& x_label, const std::string& y_label) {
  graph.Title(title.c_str(), "", -1.6);
  graph.SetRanges(x.lo, x.hi, y.lo, y.hi);
  graph.SetOrigin(x.lo, y.lo);
  graph.Grid("xy", "{xDDDDDD}");
  graph.Box("k", false);
  graph.Axis("xy");
  graph.Label('x', x_label.c_str(), 0);
  graph.Label('y', y_label.c_str(), 0);
}

void VerticalLine(mglGraph& graph, double x, Range y, const std::string& pen) {
  graph.Line(mglPoint(x, y.lo), mglPoint(x, y.hi), pen.c_str());
}

void HorizontalLine(mglGraph& graph, double y, Range x, const std::string& pen) {
  graph.Line(mglPoint(x.lo, y), mglPoint(x.hi, y), pen.c_str());
}

// Touchdowns (steps.csv) as dashed verticals: the step boundaries.
void StepBoundaries(mglGraph& graph, const FigureData& data, Range x, Range y) {
  bool first = true;
  for (double t : data.touchdown_times) {
    if (!(t >= x.lo && t <= x.hi)) continue;
    VerticalLine(graph, t, y, Pen(kStepLineColor, ";1"));
    if (first) graph.AddLegend("touchdown", Pen(kStepLineColor, ";1").c_str());
    first = false;
  }
}

void Series(mglGraph& graph, const std::vector<double>& x, const std::vector<double>& y,
            const std::string& pen, const std::string& legend, double y_scale = 1.0) {
  if (!x.empty()) graph.Plot(ToData(x), ToData(y, y_scale), pen.c_str());
  graph.AddLegend(legend.c_str(), pen.c_str());
}

void NoDataNote(mglGraph& graph, Range x, Range y, bool empty) {
  if (!empty) return;
  graph.Puts(mglPoint(0.5 * (x.lo + x.hi), 0.5 * (y.lo + y.hi)), "no data in the run", ":C",
             -1.4);
}

// Legend in a box at the panel's top right.
void BoxedLegend(mglGraph& graph) { graph.Legend(3, "#", "size 1.15"); }

// A time plot of several series with step boundaries.
struct TimeSeries {
  const std::vector<double>* values;
  const char* color;
  std::string legend;
};

void TimePanel(mglGraph& graph, const FigureData& data, const std::string& title,
               const std::string& y_label, const std::vector<TimeSeries>& series, double scale,
               std::initializer_list<double> include) {
  const Range x = TimeSpan(data);
  Range y{0, 1};
  if (!series.empty()) {
    std::vector<const std::vector<double>*> all;
    for (const auto& s : series) all.push_back(s.values);
    y = {kNaN, kNaN};
    for (const auto* values : all) {
      const Range r = SpanOf({values}, scale, include);
      y.lo = std::isfinite(y.lo) ? std::min(y.lo, r.lo) : r.lo;
      y.hi = std::isfinite(y.hi) ? std::max(y.hi, r.hi) : r.hi;
    }
  }
  // Headroom for the legend above the data.
  y.hi += 0.18 * (y.hi - y.lo);
  Frame(graph, title, x, y, "time t (s)", y_label);
  StepBoundaries(graph, data, x, y);
  for (const auto& s : series) Series(graph, data.time, *s.values, Pen(s.color, "-2"), s.legend, scale);
  NoDataNote(graph, x, y, data.time.empty());
}

std::string FormatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace

void PlotBarriers(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  std::vector<TimeSeries> series;
  const char* names[] = {"h_1 (inside O_1, l_{max})", "h_2 (outside O_2, l_{min})",
                         "h_3 (inside O_3, w_{max})", "h_4 (outside O_4, w_{min})"};
  for (int i = 0; i < 4; ++i) series.push_back({&data.barrier[i], kBarrierColors[i], names[i]});
  constexpr double kCm = 100.0;
  TimePanel(graph, data, "Step-length and step-width barriers h_i \\ge 0 (eqs. 26-36)",
            "barrier h_i (cm)", series, kCm, {0.0});
  const Range x = TimeSpan(data);
  HorizontalLine(graph, 0.0, x, Pen(kZeroLineColor, "-1"));
  graph.AddLegend("h = 0", Pen(kZeroLineColor, "-1").c_str());
  BoxedLegend(graph);
  canvas.Save(stem);
}

void PlotTorqueNorm(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  TimePanel(canvas.graph(), data, "Torque norm", "\\||u\\|| (N m)",
            {{&data.torque_norm, "#0072b2", "\\||u\\|| over the 15 actuators"}}, 1.0, {0.0});
  BoxedLegend(canvas.graph());
  canvas.Save(stem);
}

void PlotLeftLegJoints(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  TimePanel(canvas.graph(), data, "Left leg joint angles", "joint angle (rad)",
            {{&data.left_hip_pitch, "#0072b2", "hip pitch q_{12}"},
             {&data.left_knee_pitch, "#d55e00", "knee pitch q_{13}"},
             {&data.left_ankle_pitch, "#009e73", "ankle pitch q_{14}"}},
            1.0, {});
  BoxedLegend(canvas.graph());
  canvas.Save(stem);
}

void PlotHipVelocity(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  TimePanel(graph, data, "Forward hip velocity", "velocity (m/s)",
            {{&data.hip_velocity, "#0072b2", "pelvis \\dot{x} (qvel_0)"}}, 1.0,
            {0.0, data.desired_velocity});
  const std::string pen = Pen("#d55e00", "|2");
  HorizontalLine(graph, data.desired_velocity, TimeSpan(data), pen);
  graph.AddLegend(("v_d = " + FormatNumber("%.2f", data.desired_velocity) + " m/s").c_str(),
                  pen.c_str());
  BoxedLegend(graph);
  canvas.Save(stem);
}

void PlotKneePhase(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  const Range angle = SpanOf({&data.left_knee_pitch, &data.right_knee_pitch});
  Range rate = SpanOf({&data.left_knee_rate, &data.right_knee_rate});
  rate.hi += 0.15 * (rate.hi - rate.lo);
  struct Side {
    const char* title;
    const std::vector<double>* angle;
    const std::vector<double>* rate;
    const char* color;
    const char* legend;
  };
  const Side sides[] = {
      {"Left knee phase portrait", &data.left_knee_pitch, &data.left_knee_rate, "#0072b2",
       "left knee (q_{13}, \\dot{q}_{12})"},
      {"Right knee phase portrait", &data.right_knee_pitch, &data.right_knee_rate, "#d55e00",
       "right knee (q_{20}, \\dot{q}_{19})"}};
  for (int i = 0; i < 2; ++i) {
    graph.SubPlot(2, 1, i, "<_");
    Frame(graph, sides[i].title, angle, rate, "knee pitch \\theta (rad)",
          "\\dot{\\theta} (rad/s)");
    Series(graph, *sides[i].angle, *sides[i].rate, Pen(sides[i].color, "-2"), sides[i].legend);
    NoDataNote(graph, angle, rate, sides[i].angle->empty());
    BoxedLegend(graph);
    graph.ClearLegend();
  }
  canvas.Save(stem);
}

void PlotPlacement(const FigureData& data, const std::string& stem) {
  Canvas canvas(kWidth, 640);
  mglGraph& graph = canvas.graph();
  std::vector<double> xs;
  std::vector<double> ys;
  for (const auto& p : data.placements) {
    xs.insert(xs.end(), {p.target_x - p.tolerance, p.target_x + p.tolerance, p.achieved_x});
    ys.insert(ys.end(), {p.target_y - p.tolerance, p.target_y + p.tolerance, p.achieved_y});
  }
  const Range x = SpanOf({&xs});
  Range y = SpanOf({&ys}, 1.0, {0.0});
  y.hi += 0.35 * (y.hi - y.lo);
  Frame(graph, "Foot placement, top view: targets \\pm tolerance and touchdowns", x, y, "x (m)",
        "y (m)");

  // Windows: closed rectangles separated by NaN, one Plot call.
  std::vector<double> window_x;
  std::vector<double> window_y;
  std::vector<double> target_x;
  std::vector<double> target_y;
  std::array<std::vector<double>, 2> touch_x;  // [0] left, [1] right
  std::array<std::vector<double>, 2> touch_y;
  for (const auto& p : data.placements) {
    const double x0 = p.target_x - p.tolerance;
    const double x1 = p.target_x + p.tolerance;
    const double y0 = p.target_y - p.tolerance;
    const double y1 = p.target_y + p.tolerance;
    window_x.insert(window_x.end(), {x0, x1, x1, x0, x0, kNaN});
    window_y.insert(window_y.end(), {y0, y0, y1, y1, y0, kNaN});
    target_x.push_back(p.target_x);
    target_y.push_back(p.target_y);
    touch_x[p.left_foot ? 0 : 1].push_back(p.achieved_x);
    touch_y[p.left_foot ? 0 : 1].push_back(p.achieved_y);
  }
  Series(graph, window_x, window_y, Pen(kWindowColor, "-2"), "target window \\pm tolerance");
  Series(graph, target_x, target_y, Pen(kWindowColor, " +"), "target (stone centre)");
  Series(graph, touch_x[0], touch_y[0], Pen(kLeftTouchdownColor, " #o"), "left touchdown");
  Series(graph, touch_x[1], touch_y[1], Pen(kRightTouchdownColor, " #s"), "right touchdown");
  NoDataNote(graph, x, y, data.placements.empty());
  BoxedLegend(graph);
  canvas.Save(stem);
}

void PlotPlacementErrorHistogram(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  constexpr double kCm = 100.0;
  double tolerance = kNaN;
  for (const auto& p : data.placements) tolerance = std::isfinite(tolerance) ? tolerance : p.tolerance;
  if (!std::isfinite(tolerance)) tolerance = 0.025;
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
  const Panel panels[] = {
      {"Step-length error", &data.length_error, "#0072b2", "l - l_d per touchdown"},
      {"Step-width error", &data.width_error, "#d55e00", "w - w_d per touchdown"}};
  std::array<std::vector<double>, 2> counts;
  double max_count = 1;
  for (int i = 0; i < 2; ++i) {
    counts[i].assign(kBins, 0.0);
    for (double e : *panels[i].errors) {
      if (!std::isfinite(e)) continue;
      const int bin = std::clamp(static_cast<int>(std::floor((e + reach) / bin_width)), 0, kBins - 1);
      counts[i][bin] += 1;
      max_count = std::max(max_count, counts[i][bin]);
    }
  }
  std::vector<double> centres(kBins);
  for (int b = 0; b < kBins; ++b) centres[b] = (-reach + (b + 0.5) * bin_width) * kCm;
  const Range x{-reach * kCm, reach * kCm};
  const Range y{0, std::ceil(max_count * 1.3)};
  for (int i = 0; i < 2; ++i) {
    graph.SubPlot(2, 1, i, "<_");
    Frame(graph, panels[i].title, x, y, "error (cm)", "touchdowns");
    graph.Bars(ToData(centres), ToData(counts[i]), Pen(panels[i].color, "").c_str());
    graph.AddLegend(panels[i].legend, Pen(panels[i].color, "-4").c_str());
    const std::string tolerance_pen = Pen("#000000", ";2");
    for (double sign : {-1.0, 1.0}) VerticalLine(graph, sign * tolerance * kCm, y, tolerance_pen);
    graph.AddLegend(("\\pm tolerance " + FormatNumber("%.1f", tolerance * kCm) + " cm").c_str(),
                    tolerance_pen.c_str());
    NoDataNote(graph, x, y, panels[i].errors->empty());
    BoxedLegend(graph);
    graph.ClearLegend();
  }
  canvas.Save(stem);
}

void PlotQpTimes(const FigureData& data, const std::string& stem) {
  Canvas canvas;
  mglGraph& graph = canvas.graph();
  const Range x = TimeSpan(data);
  Range y = SpanOf({&data.qp_solve_us}, 1.0, {0.0});
  y.hi += 0.2 * (y.hi - y.lo);
  Frame(graph, "QP solve time per control tick", x, y, "time t (s)", "QP solve time (\\mu{}s)");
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
  NoDataNote(graph, x, y, data.qp_solve_us.empty());
  BoxedLegend(graph);
  canvas.Save(stem);
}

void PlotClf(const FigureData& data, const std::string& stem) {
  Canvas canvas(kWidth, 900);
  mglGraph& graph = canvas.graph();
  graph.SubPlot(1, 2, 0, "<_");
  TimePanel(graph, data, "Control Lyapunov function V_\\epsilon (eq. 7)", "V",
            {{&data.clf_value, "#0072b2", "V"}}, 1.0, {0.0});
  BoxedLegend(graph);
  graph.ClearLegend();
  graph.SubPlot(1, 2, 1, "<_");
  TimePanel(graph, data, "CLF relaxation \\delta (eq. 10)", "\\delta",
            {{&data.clf_relaxation, "#d55e00", "\\delta"}}, 1.0, {0.0});
  BoxedLegend(graph);
  canvas.Save(stem);
}

const std::vector<FigureSpec>& FigureSet() {
  static const std::vector<FigureSpec> figures = {
      {"barriers", "Barriers h1..h4 with the zero line (paper Figs. 7-9).", PlotBarriers},
      {"torque_norm", "Torque norm ||u|| over the 15 actuators (Fig. 10).", PlotTorqueNorm},
      {"left_leg_joints", "Left hip, knee and ankle pitch (Fig. 11).", PlotLeftLegJoints},
      {"hip_velocity", "Forward pelvis velocity against vd (Fig. 12).", PlotHipVelocity},
      {"knee_phase", "Knee-pitch phase portraits, left and right (Fig. 13).", PlotKneePhase},
      {"placement", "Targets with their tolerance windows and the achieved touchdowns (top view).",
       PlotPlacement},
      {"placement_error_hist", "Histograms of the step-length and step-width errors.",
       PlotPlacementErrorHistogram},
      {"qp_times", "QP solve time per control tick with median and p99.", PlotQpTimes},
      {"clf", "CLF value V and relaxation delta.", PlotClf},
  };
  return figures;
}

void WriteFigures(const FigureData& data, const std::string& dir) {
  for (const auto& figure : FigureSet()) figure.plot(data, (fs::path(dir) / figure.name).string());
}

}  // namespace stonewalk
