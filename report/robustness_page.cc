#include "report/robustness_page.h"

#include <mgl2/mgl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/markup.h"
#include "report/mathgl_output.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kPhaseColors[] = {"{x0072B2}", "{xD55E00}", "{x009E73}",
                                        "{xCC79A7}", "{xE69F00}", "{x56B4E9}"};

double Least(double a, double b) { return std::isnan(a) ? b : std::min(a, b); }

// The index of `value` in `values`, appended when new.
size_t IndexOf(std::vector<double>& values, double value) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i] - value) < 1e-9) return i;
  }
  values.push_back(value);
  return values.size() - 1;
}

std::string Num(double value, const char* format = "%.1f") {
  if (!std::isfinite(value)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// A ring step of 1, 2, 2.5 or 5 × 10^n giving 4 to 7 rings up to `radius`.
double RingStep(double radius) {
  const double raw = radius / 5.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

// The page goes into the command's staged directory (core/run_directory.h), which is
// renamed only once everything is written.
void WriteTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

json SummariseRobustness(const json& doc) {
  json out = doc;
  // Envelope: least over the seeds per (direction, phase).
  std::vector<double> directions, phases;
  struct Worst {
    double survived = NAN, bound = NAN, ratio = NAN;
    int seeds = 0;
  };
  std::map<std::pair<size_t, size_t>, Worst> cells;
  for (const json& p : doc["pushes"]) {
    const size_t d = IndexOf(directions, p["direction_deg"].get<double>());
    const size_t f = IndexOf(phases, p["phase"].get<double>());
    Worst& w = cells[{d, f}];
    w.survived = Least(w.survived, p["survived_Ns"].get<double>());
    w.bound = Least(w.bound, p["bound_Ns"].get<double>());
    if (p["ratio"].is_number()) w.ratio = Least(w.ratio, p["ratio"].get<double>());
    ++w.seeds;
  }
  const auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json envelope = json::array(), by_direction = json::array();
  for (size_t d = 0; d < directions.size(); ++d) {
    Worst least;
    for (size_t f = 0; f < phases.size(); ++f) {
      const auto it = cells.find({d, f});
      if (it == cells.end()) continue;
      const Worst& w = it->second;
      envelope.push_back({{"direction_deg", directions[d]},
                          {"phase", phases[f]},
                          {"survived_Ns", number(w.survived)},
                          {"bound_Ns", number(w.bound)},
                          {"ratio", number(w.ratio)},
                          {"seeds", w.seeds}});
      least.survived = Least(least.survived, w.survived);
      least.bound = Least(least.bound, w.bound);
      least.ratio = Least(least.ratio, w.ratio);
    }
    by_direction.push_back({{"direction_deg", directions[d]},
                            {"survived_Ns", number(least.survived)},
                            {"bound_Ns", number(least.bound)},
                            {"ratio", number(least.ratio)}});
  }
  out["envelope"] = envelope;
  out["by_direction"] = by_direction;
  // Mismatch: per key the range that passed on every seed.
  json ranges = json::array();
  std::vector<std::string> keys;
  for (const json& m : doc["mismatch"]) {
    const std::string key = m["key"];
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  for (const std::string& key : keys) {
    double low = -kInf, high = kInf, nominal = NAN;
    bool low_limit = true, high_limit = true, has_low = false;
    for (const json& m : doc["mismatch"]) {
      if (m["key"] != key) continue;
      nominal = m["nominal"].get<double>();
      const double to = m["passes_to"].get<double>();
      if (m["side"] == "low") {
        has_low = true;
        low = std::max(low, to);
        low_limit = low_limit && m["fails_at"].is_null();
      } else {
        high = std::min(high, to);
        high_limit = high_limit && m["fails_at"].is_null();
      }
    }
    ranges.push_back({{"key", key},
                      {"nominal", nominal},
                      {"low", has_low ? json(low) : json(nominal)},
                      {"low_is_search_limit", has_low && low_limit},
                      {"high", number(high)},
                      {"high_is_search_limit", high_limit}});
  }
  out["mismatch_ranges"] = ranges;
  return out;
}

void PlotRobustnessEnvelope(const std::vector<double>& directions_deg,
                            const std::vector<double>& phases,
                            const std::vector<std::vector<double>>& survived,
                            const std::vector<std::vector<double>>& bound,
                            const std::string& stem) {
  double radius = 1.0;
  for (const auto* rows : {&survived, &bound}) {
    for (const auto& row : *rows) {
      for (double v : row) {
        if (std::isfinite(v)) radius = std::max(radius, v);
      }
    }
  }
  const double step = RingStep(radius);
  radius = std::ceil(radius / step) * step;
  const SingleThreadedOpenMp single_thread;
  mgl_set_num_thr(1);
  {
    // 4:3, the rings round: x spans 3.45 and y 2.6 radii, the legend right of the rings.
    mglGraph graph(0, 1200, 900);
    graph.SetFontSizePT(6.0);
    const double r = radius * 1.3;
    graph.SubPlot(1, 1, 0, "");
    graph.Title("Impulse survived (solid) and pendulum bound (dashed) [N s]", "", -1.2);
    graph.SetRanges(-r, r + 0.85 * radius, -r, r);
    const auto circle = [&](double rad, const char* pen) {
      mglData x(121), y(121);
      for (int i = 0; i <= 120; ++i) {
        x.a[i] = rad * std::cos(2 * kPi * i / 120);
        y.a[i] = rad * std::sin(2 * kPi * i / 120);
      }
      graph.Plot(x, y, pen);
    };
    for (double ring = step; ring <= radius + 1e-9; ring += step) {
      circle(ring, "{xDDDDDD}");
      graph.Puts(mglPoint(ring * std::cos(kPi / 16), ring * std::sin(kPi / 16)),
                 Num(ring, "%g").c_str(), ":C", -0.9);
    }
    for (int a = 0; a < 360; a += 45) {
      const double t = a * kPi / 180;
      graph.Line(mglPoint(0, 0), mglPoint(radius * std::cos(t), radius * std::sin(t)), "{xDDDDDD}");
      const std::string label = std::to_string(a) + "°" +
                                (a == 0     ? " fwd"
                                 : a == 90  ? " left"
                                 : a == 180 ? " back"
                                 : a == 270 ? " right"
                                            : "");
      graph.Puts(mglPoint(1.1 * radius * std::cos(t), 1.1 * radius * std::sin(t)), label.c_str(),
                 ":C", -1.0);
    }
    const size_t n = directions_deg.size();
    for (size_t p = 0; p < phases.size(); ++p) {
      const std::string color = kPhaseColors[p % std::size(kPhaseColors)];
      for (int kind = 0; kind < 2; ++kind) {
        const auto& values = kind == 0 ? survived[p] : bound[p];
        const size_t points = n > 1 ? n + 1 : 1;  // closed around the directions
        mglData x(static_cast<long>(points)), y(static_cast<long>(points));
        for (size_t i = 0; i < points; ++i) {
          const double t = directions_deg[i % n] * kPi / 180;
          const double v = values[i % n];
          x.a[i] = std::isfinite(v) ? v * std::cos(t) : NAN;
          y.a[i] = std::isfinite(v) ? v * std::sin(t) : NAN;
        }
        const std::string pen = color + (kind == 0 ? "-o2" : ";1");
        graph.Plot(x, y, pen.c_str());
        char legend[80];
        std::snprintf(legend, sizeof legend, "%s, phase %.2f", kind == 0 ? "survived" : "bound",
                      phases[p]);
        graph.AddLegend(legend, pen.c_str());
      }
    }
    graph.Legend(3, "#", "size -0.9");
    SaveMathGlFigure(graph, stem);
  }
}

void WriteRobustnessPage(const std::string& dir, const json& doc) {
  std::vector<double> directions, phases;
  for (const json& e : doc["envelope"]) {
    IndexOf(directions, e["direction_deg"].get<double>());
    IndexOf(phases, e["phase"].get<double>());
  }
  std::sort(directions.begin(), directions.end());
  std::sort(phases.begin(), phases.end());
  std::vector<std::vector<double>> survived(phases.size(),
                                            std::vector<double>(directions.size(), NAN));
  std::vector<std::vector<double>> bound = survived, ratio = survived;
  for (const json& e : doc["envelope"]) {
    const size_t d = IndexOf(directions, e["direction_deg"].get<double>());
    const size_t p = IndexOf(phases, e["phase"].get<double>());
    const auto value = [&](const char* key) {
      return e[key].is_number() ? e[key].get<double>() : NAN;
    };
    survived[p][d] = value("survived_Ns");
    bound[p][d] = value("bound_Ns");
    ratio[p][d] = value("ratio");
  }
  const bool has_pushes = !directions.empty();
  if (has_pushes) {
    PlotRobustnessEnvelope(directions, phases, survived, bound,
                           (fs::path(dir) / "envelope").string());
  }
  std::string seeds;
  for (const json& s : doc["seeds"]) seeds += (seeds.empty() ? "" : ", ") + s.dump();
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Robustness: " +
      EscapeMarkup(doc["scenario"].get<std::string>()) +
      "</title><style>body{font-family:sans-serif;margin:2em;max-width:1100px}"
      "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 8px;"
      "text-align:right}th{background:#f4f4f4}.low{background:#fde0dd}</style></head><body>\n";
  html += "<h1>Robustness envelope: " + EscapeMarkup(doc["scenario"].get<std::string>()) +
          "</h1>\n<p>Seeds " + EscapeMarkup(seeds) + "; " + doc["steps"].dump() +
          " steps per run; " + doc["runs"].dump() + " runs in " +
          Num(doc["wall_s"].get<double>(), "%.0f") +
          " s. A run passes when it completes, every touchdown is on its stone within the "
          "window, no QP fails and every barrier stays above −1 mm.</p>\n";
  html +=
      "<h2>Nominal runs</h2>\n<table><tr><th>seed</th><th>passes</th><th>pushed single "
      "support: start + duration [s]</th><th>stance</th><th>m [kg]</th><th>z0 [m]</th></tr>\n";
  for (const json& n : doc["nominal"]) {
    const bool ok = n["passed"].get<bool>();
    html += "<tr><td>" + n["seed"].dump() + "</td><td>" +
            (ok ? "yes" : "no: " + EscapeMarkup(n.value("reason", ""))) + "</td>";
    if (ok) {
      html += "<td>" + Num(n["single_support_start_s"].get<double>(), "%.3f") + " + " +
              Num(n["single_support_s"].get<double>(), "%.3f") + "</td><td>" +
              EscapeMarkup(n["stance"].get<std::string>()) + "</td><td>" +
              Num(n["mass_kg"].get<double>()) + "</td><td>" +
              Num(n["com_height_m"].get<double>(), "%.3f") + "</td>";
    } else {
      html += "<td></td><td></td><td></td><td></td>";
    }
    html += "</tr>\n";
  }
  html += "</table>\n";
  if (has_pushes) {
    const json& push = doc["push"];
    html += "<h2>Pushes</h2>\n<p>On the pelvis, a constant horizontal force for " +
            Num(push["duration_s"].get<double>(), "%.2f") + " s from the given share of step " +
            push["step"].dump() +
            "'s single support; direction 0° is forward (+x), 90° left (+y). Each cell: the "
            "largest impulse that still passes on every seed (bisection to 1 N·s) / the linear "
            "inverted pendulum's bound on the same stones (least over the seeds), and their "
            "least ratio; below 0.7 is shaded.</p>\n"
            "<img src=\"envelope.png\" alt=\"polar figure of the impulse survived\" "
            "width=\"700\">\n<table><tr><th>direction</th>";
    for (double p : phases) html += "<th>phase " + Num(p, "%.2f") + "</th>";
    html += "</tr>\n";
    for (size_t d = 0; d < directions.size(); ++d) {
      html += "<tr><th>" + Num(directions[d], "%.0f") + "°</th>";
      for (size_t p = 0; p < phases.size(); ++p) {
        const bool low = std::isfinite(ratio[p][d]) && ratio[p][d] < 0.7;
        html += std::string("<td") + (low ? " class=\"low\"" : "") + ">" +
                Num(survived[p][d], "%.0f") + " / " + Num(bound[p][d]) + " (" +
                Num(ratio[p][d], "%.2f") + ")</td>";
      }
      html += "</tr>\n";
    }
    html += "</table>\n";
  }
  if (!doc["mismatch_ranges"].empty()) {
    html +=
        "<h2>Model and sensing mismatch</h2>\n<p>Each key alone, the others nominal: the "
        "range from nominal that passed on every seed (≥ or ≤: the search's limit passed "
        "too).</p>\n<table><tr><th>key</th><th>nominal</th><th>passes down to</th><th>passes "
        "up to</th></tr>\n";
    for (const json& r : doc["mismatch_ranges"]) {
      const bool searched_low = r["low"] != r["nominal"];
      html += "<tr><th>" + EscapeMarkup(r["key"].get<std::string>()) + "</th><td>" +
              Num(r["nominal"].get<double>(), "%g") + "</td><td>" +
              (searched_low ? std::string(r["low_is_search_limit"].get<bool>() ? "≤ " : "") +
                                  Num(r["low"].get<double>(), "%g")
                            : "(nominal)") +
              "</td><td>" + (r["high_is_search_limit"].get<bool>() ? "≥ " : "") +
              (r["high"].is_number() ? Num(r["high"].get<double>(), "%g") : "–") + "</td></tr>\n";
    }
    html += "</table>\n";
  }
  html += "<p><a href=\"robustness.json\">robustness.json</a></p>\n</body></html>\n";
  WriteTextFile(fs::path(dir) / "index.html", html);
}

}  // namespace stonewalk
