#include "report/html_report.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/markup.h"
#include "core/run_directory.h"
#include "core/statistics.h"
#include "report/comparison_table.h"
#include "report/figures.h"
#include "report/metrics.h"
#include "report/run_data.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

std::string Centimetres(double metres) { return FormatOrDash("%.2f cm", metres * 100.0); }

std::string Microseconds(double us) { return FormatOrDash("%.1f &micro;s", us); }

std::string Percent(double fraction) { return FormatOrDash("%.0f %%", fraction * 100.0); }

// A file written beside its destination and renamed over it on Commit(); removed
// if never committed.
class StagedFile {
 public:
  explicit StagedFile(fs::path final_path)
      : final_(std::move(final_path)),
        staging_(final_.string() + ".partial-" + std::to_string(getpid())) {}
  ~StagedFile() {
    std::error_code ec;
    if (!committed_) fs::remove(staging_, ec);
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  void Write(const std::string& text) {
    std::ofstream out(staging_, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + staging_.string());
  }
  void Commit() {
    fs::rename(staging_, final_);
    committed_ = true;
  }

 private:
  fs::path final_;
  fs::path staging_;
  bool committed_ = false;
};

// Shared page head: inline style and a load check that marks every image as loaded
// or broken (read back by the headless-browser test).
std::string PageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         EscapeMarkup(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;max-width:1240px;margin:1em auto;padding:0 1em;"
         "color:#222}\n"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em}\n"
         "th,td{border:1px solid #bbb;padding:0.25em 0.6em;text-align:left;"
         "vertical-align:top}\n"
         "th{background:#eee}\n"
         "figure{margin:1.5em 0}\nfigure img{max-width:100%;border:1px solid #ddd}\n"
         ".ok{color:#05792b;font-weight:bold}.bad{color:#b00020;font-weight:bold}\n"
         "video,.strip{max-width:100%}\n"
         ".thumbs figure{display:inline-block;width:49%;margin:0.5em 0}\n"
         "</style>\n" +
         ImageLoadProbeScript() + "</head>\n<body>\n";
}

std::string StatusClass(const std::string& status) {
  return status == "ok" || status == "walked" || status == "completed" ? "ok" : "bad";
}

std::string BarrierVerdict(const RunMetrics& m) {
  if (!m.barriers_computed()) return "not computed (the controller wrote no barriers)";
  return m.barriers_satisfied() ? "<span class=\"ok\">yes</span>" : "<span class=\"bad\">no</span>";
}

void Row(std::ostringstream& html, const std::string& name, const std::string& value) {
  html << "<tr><th>" << name << "</th><td>" << value << "</td></tr>\n";
}

std::string MetricsTable(const RunMetrics& m) {
  std::ostringstream html;
  html << "<table id=\"metrics\">\n";
  Row(html, "status",
      "<span class=\"" + StatusClass(m.status) + "\">" + EscapeMarkup(m.status) + "</span>");
  Row(html, "steps (touchdowns / stones)",
      std::to_string(m.steps) + " / " + std::to_string(m.planned_steps));
  Row(html, "missed stones", std::to_string(m.missed_stones));
  Row(html, "falls", std::to_string(m.falls));
  if (!m.failure_reason.empty()) Row(html, "stopped because", EscapeMarkup(m.failure_reason));
  Row(html, "forward placement error |x &minus; x<sub>target</sub>| max / mean",
      Centimetres(m.length_error_max) + " / " + Centimetres(m.length_error_mean));
  Row(html, "lateral placement error |y &minus; y<sub>target</sub>| max / mean",
      Centimetres(m.width_error_max) + " / " + Centimetres(m.width_error_mean));
  Row(html, "touchdowns within tolerance", Percent(m.within_tolerance_fraction));
  for (int i = 0; i < 4; ++i) {
    Row(html, "min h<sub>" + std::to_string(i + 1) + "</sub>", Centimetres(m.barrier_min[i]));
  }
  Row(html, "barriers h &ge; 0 throughout", BarrierVerdict(m));
  std::string statuses;
  for (const auto& [status, count] : m.qp_status_counts) {
    statuses += (statuses.empty() ? "" : ", ") + EscapeMarkup(status) + " " + std::to_string(count);
  }
  Row(html, "QP failures / QP solves / control ticks",
      std::to_string(m.qp_failures) + " / " + std::to_string(m.qp_solves) + " / " +
          std::to_string(m.ticks) + (statuses.empty() ? "" : " (" + statuses + ")"));
  Row(html, "QP solve time median / p99 / max",
      Microseconds(m.qp_us_median) + " / " + Microseconds(m.qp_us_p99) + " / " +
          Microseconds(m.qp_us_max));
  for (const auto& [phase, seconds] : m.wall_times_s) {
    Row(html, "wall time: " + EscapeMarkup(phase), FormatOrDash("%.2f s", seconds));
  }
  html << "</table>\n";
  return html.str();
}

std::string RunReportHtml(const RunMetrics& m, bool has_strip, bool has_video) {
  std::ostringstream html;
  html << PageStart("stonewalk run: " + m.scenario);
  html << "<h1>stonewalk run: " << EscapeMarkup(m.scenario) << "</h1>\n";
  html << "<p>scenario <b>" << EscapeMarkup(m.scenario) << "</b>, seed <b>" << m.seed
       << "</b>, status <span class=\"" << StatusClass(m.status) << "\">" << EscapeMarkup(m.status)
       << "</span></p>\n";
  html << "<h2>Metrics</h2>\n" << MetricsTable(m);
  html << "<h2>Figures</h2>\n";
  for (const auto& figure : FigureSet()) {
    const std::string name = figure.name;
    html << "<figure id=\"" << name << "\"><a href=\"figures/" << name
         << ".svg\"><img src=\"figures/" << name << ".png\" alt=\"" << EscapeMarkup(figure.caption)
         << "\"></a>\n<figcaption>" << EscapeMarkup(figure.caption) << " (<a href=\"figures/"
         << name << ".svg\">SVG</a>)</figcaption></figure>\n";
  }
  html << "<h2>Snapshot strip</h2>\n";
  if (has_strip) {
    html << "<img class=\"strip\" src=\"strip.png\" alt=\"the robot at every touchdown\">\n";
  } else {
    html << "<p>No strip.png in this run.</p>\n";
  }
  html << "<h2>Video</h2>\n";
  if (has_video) {
    // The strip is the poster; the page records the video's duration once its metadata
    // has loaded (data-video-duration, read back by the headless-browser test).
    html << "<video id=\"run-video\" src=\"video.mp4\""
         << (has_strip ? " poster=\"strip.png\"" : "")
         << " controls preload=\"metadata\"></video>\n"
            "<script>\n"
            "(function () {\n"
            "  var video = document.getElementById('run-video');\n"
            "  video.addEventListener('loadedmetadata', function () {\n"
            "    document.body.setAttribute('data-video-duration', String(video.duration));\n"
            "  });\n"
            "  video.addEventListener('error', function () {\n"
            "    document.body.setAttribute('data-video-error', String(video.error && "
            "video.error.code));\n"
            "  });\n"
            "})();\n"
            "</script>\n";
  } else {
    html << "<p>No video.mp4 in this run (run without <code>--no-video</code> to get "
            "one).</p>\n";
  }
  html << "</body>\n</html>\n";
  return html.str();
}

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

struct PaperCase {
  const char* range;
  const char* result;
};

// docs/method.md §1: the paper's per-step ranges and outcome.
PaperCase PaperCaseFor(const std::string& scenario) {
  if (scenario == "flat") {
    return {"nominal: l<sub>d</sub> 36.6 cm, w<sub>d</sub> 23.3 cm, 0.6 m/s", "periodic walking"};
  }
  if (scenario == "case1") {
    return {"l<sub>d</sub> 22&ndash;50 cm, w<sub>d</sub> nominal",
            "every stone reached, CBFs strictly satisfied"};
  }
  if (scenario == "case2") {
    return {"w<sub>d</sub> 12&ndash;33 cm, l<sub>d</sub> nominal",
            "every stone reached, CBFs strictly satisfied"};
  }
  if (scenario == "case3") {
    return {"l<sub>d</sub> 24&ndash;47 cm, w<sub>d</sub> 20&ndash;33 cm",
            "every stone reached, CBFs strictly satisfied"};
  }
  return {"&mdash; (not a paper case)", "&mdash;"};
}

std::string CmRange(double lo, double hi) {
  if (!std::isfinite(lo)) return "&mdash;";
  return FormatOrDash("%.1f", lo * 100.0) + "&ndash;" + FormatOrDash("%.1f cm", hi * 100.0);
}

// The controllers compared on the held-out seeds, from the shipped suite totals.
std::string ComparisonSection(const std::string& comparison_csv) {
  std::string html =
      "<h2>Controllers compared</h2>\n<p>The runs above are one seed each. This table is "
      "<code>stonewalk suite assets/eval/comparison.toml</code> on the held-out seeds (never "
      "used in tuning), 30 steps a run; a run passes when it completes, every touchdown is on "
      "its stone and within tolerance, no QP fails and every barrier minimum is at least "
      "&minus;1 mm. The suite's <code>scenarios.csv</code> is shipped as "
      "<code>assets/eval/comparison_scenarios.csv</code>.</p>\n";
  if (!IsFile(comparison_csv)) {
    return html + "<p>(" + EscapeMarkup(comparison_csv) + " is missing.)</p>\n";
  }
  return html + ComparisonTableHtml(ReadScenarioTotals(comparison_csv));
}

std::string IndexHtml(const fs::path& out_dir, const std::vector<std::string>& run_dirs,
                      const std::vector<RunMetrics>& metrics, const std::string& comparison) {
  std::ostringstream html;
  html << PageStart("stonewalk demo");
  html << "<h1>stonewalk demo</h1>\n<p>DURUS-like humanoid on stepping stones with the "
          "CLF-ECBF-QP controller of Nguyen et al., CDC 2016. Each run is compared with the "
          "paper's case.</p>\n";
  html << "<table id=\"summary\">\n<tr><th>run</th><th>paper's range</th><th>targets "
          "drawn (l<sub>d</sub> / w<sub>d</sub>)</th><th>paper's result</th><th>steps / "
          "stones</th><th>status</th><th>min h (cm)</th><th>h &ge; 0</th><th>max |placement "
          "error| forward / lateral</th><th>within tolerance</th><th>QP failures</th><th>QP median "
          "/ "
          "p99</th></tr>\n";
  for (size_t i = 0; i < run_dirs.size(); ++i) {
    const RunMetrics& m = metrics[i];
    const PaperCase paper = PaperCaseFor(m.scenario);
    const fs::path report = fs::path(run_dirs[i]) / "report.html";
    const std::string link =
        fs::relative(fs::absolute(report), fs::absolute(out_dir)).generic_string();
    const double min_h = FiniteMin({m.barrier_min.begin(), m.barrier_min.end()});
    html << "<tr><td>";
    if (IsFile(report)) {
      html << "<a href=\"" << EscapeMarkup(link) << "\">" << EscapeMarkup(m.scenario) << "</a>";
    } else {
      html << EscapeMarkup(m.scenario) << " (no report)";
    }
    html << " (seed " << m.seed << ")</td><td>" << paper.range << "</td><td>"
         << CmRange(m.target_length_min, m.target_length_max) << " / "
         << CmRange(m.target_width_min, m.target_width_max) << "</td><td>" << paper.result
         << "</td><td>" << m.steps << " / " << m.planned_steps << "</td><td class=\""
         << StatusClass(m.status) << "\">" << EscapeMarkup(m.status) << "</td><td>"
         << FormatOrDash("%.2f", min_h * 100.0) << "</td><td>" << BarrierVerdict(m) << "</td><td>"
         << Centimetres(m.length_error_max) << " / " << Centimetres(m.width_error_max)
         << "</td><td>" << Percent(m.within_tolerance_fraction) << "</td><td>" << m.qp_failures
         << "</td><td>" << Microseconds(m.qp_us_median) << " / " << Microseconds(m.qp_us_p99)
         << "</td></tr>\n";
  }
  html << "</table>\n" << comparison;
  html << "<h2>Barriers of each run</h2>\n<div class=\"thumbs\">\n";
  for (size_t i = 0; i < run_dirs.size(); ++i) {
    const fs::path barriers = fs::path(run_dirs[i]) / "figures" / "barriers.png";
    if (!IsFile(barriers)) continue;
    const std::string src =
        fs::relative(fs::absolute(barriers), fs::absolute(out_dir)).generic_string();
    html << "<figure><img src=\"" << EscapeMarkup(src) << "\" alt=\"barriers of "
         << EscapeMarkup(metrics[i].scenario) << "\"><figcaption>"
         << EscapeMarkup(metrics[i].scenario)
         << ": barriers h<sub>1</sub>..h<sub>4</sub></figcaption></figure>\n";
  }
  html << "</div>\n</body>\n</html>\n";
  return html.str();
}

}  // namespace

void WriteRunReport(const std::string& run_dir, bool media_to_come) {
  const fs::path dir(run_dir);
  const RunData run = ReadRunData(run_dir);
  const RunMetrics metrics = ComputeMetrics(run);

  StagedDirectory figures((dir / "figures").string());
  WriteFigures(run.figures, figures.path());
  StagedFile report(dir / "report.html");
  report.Write(RunReportHtml(metrics, media_to_come || IsFile(dir / "strip.png"),
                             media_to_come || IsFile(dir / "video.mp4")));
  figures.Commit();
  report.Commit();
}

void WriteDemoIndex(const std::string& out_dir, const std::vector<std::string>& run_names,
                    const std::string& comparison_csv) {
  std::vector<std::string> run_dirs;
  for (const auto& name : run_names) run_dirs.push_back((fs::path(out_dir) / name).string());
  std::vector<RunMetrics> metrics;
  for (const auto& run_dir : run_dirs) metrics.push_back(ComputeMetrics(ReadRunData(run_dir)));
  const std::string comparison = ComparisonSection(comparison_csv);
  StagedFile index(fs::path(out_dir) / "index.html");
  index.Write(IndexHtml(out_dir, run_dirs, metrics, comparison));
  index.Commit();
}

}  // namespace stonewalk
