#include "suite/suite_pages.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/json_file.h"
#include "core/markup.h"
#include "suite/run_verdict.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// A CSV field: quoted when it holds a separator, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Number(const nlohmann::json& value, const char* format = "%.6g") {
  if (!value.is_number()) return "";
  char text[64];
  std::snprintf(text, sizeof text, format, value.get<double>());
  return text;
}

std::string Text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (value.is_number_unsigned()) return std::to_string(value.get<unsigned long long>());
  return Number(value);
}

void WriteFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path staging = path.string() + ".partial-" + std::to_string(getpid());
  {
    std::ofstream out(staging, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(staging, ec);
      throw std::runtime_error("cannot write " + staging.string());
    }
  }
  fs::rename(staging, path);
}

// The pass rate of each scenario, as horizontal bars.
std::string PassRateSvg(const nlohmann::json& scenarios) {
  const int rows = static_cast<int>(scenarios.size());
  const int width = 640, left = 120, bar = 22, gap = 8, top = 10;
  const int height = top + rows * (bar + gap) + 30;
  const int span = width - left - 80;
  std::ostringstream svg;
  svg << "<svg id=\"pass-rate\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  int row = 0;
  for (const auto& [name, counts] : scenarios.items()) {
    const int runs = counts["runs"].get<int>(), passed = counts["passed"].get<int>();
    const double rate = runs > 0 ? static_cast<double>(passed) / runs : 0.0;
    const int y = top + row * (bar + gap);
    svg << "<text x=\"" << left - 8 << "\" y=\"" << y + bar - 6 << "\" text-anchor=\"end\">"
        << EscapeMarkup(name) << "</text>\n<rect x=\"" << left << "\" y=\"" << y << "\" width=\""
        << span << "\" height=\"" << bar << "\" fill=\"#f3d4d8\"/>\n<rect x=\"" << left << "\" y=\""
        << y << "\" width=\"" << static_cast<int>(std::lround(rate * span)) << "\" height=\"" << bar
        << "\" fill=\"#2e9d55\"/>\n<text x=\"" << left + span + 6 << "\" y=\"" << y + bar - 6
        << "\">" << passed << "/" << runs << "</text>\n";
    ++row;
  }
  const int axis = top + rows * (bar + gap) + 14;
  svg << "<text x=\"" << left << "\" y=\"" << axis << "\">0 %</text><text x=\"" << left + span
      << "\" y=\"" << axis << "\" text-anchor=\"end\">100 % passed</text>\n</svg>\n";
  return svg.str();
}

// Per run, the largest forward and lateral placement error, against its tolerance.
std::string PlacementErrorSvg(const nlohmann::json& runs) {
  const int count = static_cast<int>(runs.size());
  const int left = 50, top = 10, plot_h = 200;
  const int slot = std::max(8, std::min(40, 900 / std::max(count, 1)));
  const int width = std::max(640, left + count * slot + 20), height = top + plot_h + 50;
  double largest = 0.0;
  for (const nlohmann::json& r : runs) {
    largest = std::max(largest, r["tolerance"].get<double>());
    for (const char* axis : {"length", "width"}) {
      const nlohmann::json& v = r["placement_error_max"][axis];
      if (v.is_number()) largest = std::max(largest, v.get<double>());
    }
  }
  largest = largest > 0.0 ? largest * 1.1 : 0.01;
  const auto y_of = [&](double metres) {
    return top + plot_h - static_cast<int>(std::lround(metres / largest * plot_h));
  };
  std::ostringstream svg;
  svg << "<svg id=\"placement-error\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<line x1=\"" << left << "\" y1=\"" << top + plot_h << "\" x2=\"" << width - 10
      << "\" y2=\"" << top + plot_h << "\" stroke=\"#444\"/>\n"
      << "<text x=\"" << left - 4 << "\" y=\"" << y_of(largest / 1.1) + 4
      << "\" text-anchor=\"end\">" << Number(largest / 1.1 * 100.0, "%.1f") << "</text>\n"
      << "<text x=\"" << left - 4 << "\" y=\"" << top + plot_h + 4
      << "\" text-anchor=\"end\">0</text>\n"
      << "<text x=\"" << left << "\" y=\"" << height - 8
      << "\">max |error| per run [cm]: forward (blue), lateral (orange); dashed: "
         "tolerance</text>\n";
  for (int i = 0; i < count; ++i) {
    const nlohmann::json& r = runs[static_cast<size_t>(i)];
    const int x = left + i * slot;
    const int bar = std::max(2, slot / 2 - 2);
    int k = 0;
    for (const char* axis : {"length", "width"}) {
      const nlohmann::json& v = r["placement_error_max"][axis];
      if (v.is_number()) {
        const int y = y_of(v.get<double>());
        svg << "<rect x=\"" << x + 1 + k * bar << "\" y=\"" << y << "\" width=\"" << bar
            << "\" height=\"" << top + plot_h - y << "\" fill=\""
            << (k == 0 ? "#3465a4" : "#e8802a") << "\"><title>"
            << EscapeMarkup(r["name"].get<std::string>()) << " " << axis << " "
            << Number(v.get<double>() * 100.0, "%.2f") << " cm</title></rect>\n";
      }
      ++k;
    }
    const int tol = y_of(r["tolerance"].get<double>());
    svg << "<line x1=\"" << x << "\" y1=\"" << tol << "\" x2=\"" << x + slot << "\" y2=\"" << tol
        << "\" stroke=\"#b00020\" stroke-dasharray=\"4 2\"/>\n";
    if (r["passed"] == false) {
      svg << "<text x=\"" << x + slot / 2 << "\" y=\"" << top + plot_h + 14
          << "\" text-anchor=\"middle\" fill=\"#b00020\">&#x2717;</text>\n";
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace

std::string FailureText(const nlohmann::json& failure) {
  if (!failure.is_object()) return "";
  std::string text = failure.value("reason", "");
  const nlohmann::json& step = failure["step"];
  const nlohmann::json& t = failure["t"];
  if (step.is_number() || t.is_number()) {
    text += " (";
    if (step.is_number()) text += "step " + Text(step);
    if (step.is_number() && t.is_number()) text += ", ";
    if (t.is_number()) text += "t = " + Number(t, "%.3f") + " s";
    text += ")";
  }
  return text;
}

std::string SummaryCsv(const nlohmann::json& summary) {
  std::ostringstream csv;
  csv << "name,scenario,seed,status,passed,steps_planned,touchdowns,on_stone,within_tolerance,"
         "qp_failures,barrier_min,length_error_max,width_error_max,failure_reason,failure_step,"
         "failure_t,wall_s\n";
  for (const nlohmann::json& r : summary["runs"]) {
    const nlohmann::json& failure = r["failure"];
    const bool failed = failure.is_object();
    csv << CsvField(r["name"].get<std::string>()) << ","
        << CsvField(r["scenario"].get<std::string>()) << "," << Text(r["seed"]) << ","
        << Text(r["status"]) << "," << Text(r["passed"]) << "," << Text(r["steps_planned"]) << ","
        << Text(r["touchdowns"]) << "," << Text(r["on_stone"]) << "," << Text(r["within_tolerance"])
        << "," << Text(r["qp_failures"]) << "," << Number(r["barrier_min"]) << ","
        << Number(r["placement_error_max"]["length"]) << ","
        << Number(r["placement_error_max"]["width"]) << ","
        << (failed ? CsvField(failure.value("reason", "")) : "") << ","
        << (failed ? Text(failure["step"]) : "") << "," << (failed ? Number(failure["t"]) : "")
        << "," << Number(r["wall_s"], "%.3f") << "\n";
  }
  return csv.str();
}

std::string ScenariosCsv(const nlohmann::json& summary) {
  std::ostringstream csv;
  csv << "scenario,runs,passed,touchdowns,within_tolerance,barrier_min,barrier_active_fraction,"
         "mean_torque_norm,cost_of_transport,seed_first,seed_last\n";
  for (const auto& [name, s] : summary["totals"]["scenarios"].items()) {
    csv << CsvField(name) << "," << Text(s["runs"]) << "," << Text(s["passed"]) << ","
        << Text(s["touchdowns"]) << "," << Text(s["within_tolerance"]) << ","
        << Number(s["barrier_min"]) << "," << Number(s["barrier_active_fraction"]) << ","
        << Number(s["mean_torque_norm"]) << "," << Number(s["cost_of_transport"]) << ","
        << Text(s["seed_range"][0]) << "," << Text(s["seed_range"][1]) << "\n";
  }
  return csv.str();
}

std::string JunitXml(const nlohmann::json& summary) {
  const nlohmann::json& totals = summary["totals"];
  const std::string suite = summary["suite"].get<std::string>();
  const int errors = totals["errors"].get<int>();
  const int failures = totals["failed"].get<int>() - errors;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"stonewalk\" tests=\""
      << totals["runs"].get<int>() << "\" failures=\"" << failures << "\" errors=\"" << errors
      << "\" time=\"" << Number(totals["wall_s"], "%.3f") << "\">\n  <testsuite name=\""
      << EscapeMarkup(suite) << "\" tests=\"" << totals["runs"].get<int>() << "\" failures=\""
      << failures << "\" errors=\"" << errors << "\" skipped=\"0\" time=\""
      << Number(totals["wall_s"], "%.3f") << "\">\n";
  for (const nlohmann::json& r : summary["runs"]) {
    xml << "    <testcase classname=\""
        << EscapeMarkup(suite + "." + r["scenario"].get<std::string>()) << "\" name=\""
        << EscapeMarkup(r["name"].get<std::string>()) << "\" time=\"" << Number(r["wall_s"], "%.3f")
        << "\"";
    if (r["passed"].get<bool>()) {
      xml << "/>\n";
      continue;
    }
    const std::string element = r["status"] == "error" ? "error" : "failure";
    const std::string text = FailureText(r["failure"]);
    xml << ">\n      <" << element << " message=\"" << EscapeMarkup(text) << "\" type=\""
        << EscapeMarkup(Text(r["status"])) << "\">" << EscapeMarkup(r["name"].get<std::string>())
        << ": " << EscapeMarkup(text) << "; " << Text(r["touchdowns"]) << " of "
        << Text(r["steps_planned"]) << " touchdowns, " << Text(r["within_tolerance"])
        << " within tolerance</" << element << ">\n    </testcase>\n";
  }
  xml << "  </testsuite>\n</testsuites>\n";
  return xml.str();
}

std::string SuiteIndexHtml(const nlohmann::json& summary) {
  const nlohmann::json& totals = summary["totals"];
  const std::string suite = summary["suite"].get<std::string>();
  std::ostringstream html;
  html
      << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>stonewalk "
         "suite: "
      << EscapeMarkup(suite)
      << "</title>\n<style>\n"
         "body{font-family:sans-serif;max-width:1240px;margin:1em auto;padding:0 1em;color:#222}\n"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em}\n"
         "th,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;vertical-align:middle}\n"
         "th{background:#eee}\n.pass{color:#05792b;font-weight:bold}"
         ".fail{color:#b00020;font-weight:bold}\n"
         "img.thumb{max-width:320px;max-height:90px;border:1px solid #ddd}\n"
         "svg{max-width:100%;height:auto}\n"
         "</style>\n"
      << ImageLoadProbeScript() << "</head>\n<body>\n";
  const int runs = totals["runs"].get<int>(), passed = totals["passed"].get<int>();
  html << "<h1>stonewalk suite: " << EscapeMarkup(suite) << "</h1>\n<p id=\"totals\"><b>" << passed
       << " of " << runs << " runs passed</b> ("
       << Number(totals["pass_rate"].get<double>() * 100.0, "%.0f") << " %); "
       << Text(totals["within_tolerance"]) << " of " << Text(totals["touchdowns"])
       << " touchdowns within tolerance. A run passes when it completes, every touchdown is on "
          "its stone and within tolerance, no QP fails and every barrier minimum is at least "
       << Number(kBarrierFloor * 1000.0, "%.0f") << " mm.</p>\n";
  html << "<h2>Pass rate per scenario</h2>\n" << PassRateSvg(totals["scenarios"]);
  html << "<table id=\"scenarios\">\n<tr><th>scenario</th><th>runs passing</th><th>touchdowns "
          "within tolerance</th><th>min barrier (mm)</th><th>barrier-active share of single "
          "support</th><th>mean &#8214;u&#8214; (N&middot;m)</th><th>cost of transport</th>"
          "<th>seeds</th></tr>\n";
  for (const auto& [name, t] : totals["scenarios"].items()) {
    const auto cell = [](const nlohmann::json& v, const char* format, double scale = 1.0) {
      return FormatOrDash(format, v.is_number() ? v.get<double>() * scale : NAN);
    };
    html << "<tr><td>" << EscapeMarkup(name) << "</td><td>" << Text(t["passed"]) << " / "
         << Text(t["runs"]) << "</td><td>" << Text(t["within_tolerance"]) << " / "
         << Text(t["touchdowns"]) << "</td><td>" << cell(t["barrier_min"], "%.1f", 1000.0)
         << "</td><td>" << cell(t["barrier_active_fraction"], "%.2f") << "</td><td>"
         << cell(t["mean_torque_norm"], "%.0f") << "</td><td>"
         << cell(t["cost_of_transport"], "%.2f") << "</td><td>" << Text(t["seed_range"][0])
         << "&ndash;" << Text(t["seed_range"][1]) << "</td></tr>\n";
  }
  html << "</table>\n";
  html << "<h2>Placement error per run</h2>\n" << PlacementErrorSvg(summary["runs"]);
  html << "<h2>Runs</h2>\n<table id=\"runs\">\n<tr><th>run</th><th>result</th><th>touchdowns on "
          "stone / within tolerance / planned</th><th>min barrier (mm)</th><th>max |error| "
          "forward / lateral (cm)</th><th>failure</th><th>wall (s)</th><th>strip</th><th>video"
          "</th></tr>\n";
  for (const nlohmann::json& r : summary["runs"]) {
    const std::string name = r["name"].get<std::string>();
    const nlohmann::json& files = r["files"];
    const bool ok = r["passed"].get<bool>();
    html << "<tr class=\"" << (ok ? "run-pass" : "run-fail") << "\"><td>";
    if (files.value("report", false)) {
      html << "<a href=\"" << EscapeMarkup(name) << "/report.html\">" << EscapeMarkup(name)
           << "</a>";
    } else {
      html << EscapeMarkup(name);
    }
    html << "</td><td class=\"" << (ok ? "pass" : "fail") << "\">" << (ok ? "pass" : "FAIL")
         << "</td><td>" << Text(r["on_stone"]) << " / " << Text(r["within_tolerance"]) << " / "
         << Text(r["steps_planned"]) << "</td><td>"
         << (r["barrier_min"].is_number() ? Number(r["barrier_min"].get<double>() * 1000.0, "%.2f")
                                          : "&mdash;")
         << "</td><td>";
    for (const char* axis : {"length", "width"}) {
      const nlohmann::json& v = r["placement_error_max"][axis];
      html << (v.is_number() ? Number(v.get<double>() * 100.0, "%.2f") : "&mdash;")
           << (axis[0] == 'l' ? " / " : "");
    }
    html << "</td><td>" << EscapeMarkup(FailureText(r["failure"])) << "</td><td>"
         << Number(r["wall_s"], "%.1f") << "</td><td>";
    if (files.value("strip", false)) {
      html << "<img class=\"thumb\" src=\"" << EscapeMarkup(name) << "/strip.png\" alt=\"strip of "
           << EscapeMarkup(name) << "\">";
    }
    html << "</td><td>";
    if (files.value("video", false)) {
      html << "<a href=\"" << EscapeMarkup(name) << "/video.mp4\">video.mp4</a>";
    }
    html << "</td></tr>\n";
  }
  html << "</table>\n<p>summary.json, summary.csv and junit.xml beside this page hold the same "
          "runs; scenarios.csv their totals per scenario.</p>\n</body>\n</html>\n";
  return html.str();
}

void WriteSuitePages(const std::string& out_dir, const nlohmann::json& summary) {
  const fs::path dir(out_dir);
  WriteJson((dir / "summary.json").string(), summary);
  WriteFileAtomically(dir / "summary.csv", SummaryCsv(summary));
  WriteFileAtomically(dir / "scenarios.csv", ScenariosCsv(summary));
  WriteFileAtomically(dir / "junit.xml", JunitXml(summary));
  WriteFileAtomically(dir / "index.html", SuiteIndexHtml(summary));
}

}  // namespace stonewalk
