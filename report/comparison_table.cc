#include "report/comparison_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/markup.h"

namespace stonewalk {
namespace {

struct ControllerLabel {
  const char* name;
  const char* label;
};

// What each of the comparison's scenario variants runs (assets/eval/*.toml).
constexpr ControllerLabel kControllers[] = {
    {"planned", "planned (pendulum planner + IK)"},
    {"gait", "gait + ECBF (one HZD gait: the paper)"},
    {"library", "library + ECBF (a gait per step)"},
    {"library-nobarriers", "library without barriers"},
    {"library-nofeedback", "library without the added feedback"},
};

std::string ControllerLabelFor(const std::string& controller) {
  for (const ControllerLabel& c : kControllers) {
    if (controller == c.name) return c.label;
  }
  return EscapeMarkup(controller);
}

int ControllerRank(const std::string& controller) {
  for (size_t i = 0; i < std::size(kControllers); ++i) {
    if (controller == kControllers[i].name) return static_cast<int>(i);
  }
  return static_cast<int>(std::size(kControllers));
}

}  // namespace

std::vector<ScenarioTotalsRow> ReadScenarioTotals(const std::string& path) {
  const CsvTable table = ReadCsv(path);
  const int scenario = table.column("scenario"), runs = table.column("runs"),
            passed = table.column("passed"), touchdowns = table.column("touchdowns"),
            within = table.column("within_tolerance"), barrier_min = table.column("barrier_min"),
            active = table.column("barrier_active_fraction"),
            torque = table.column("mean_torque_norm"), cot = table.column("cost_of_transport"),
            seed_first = table.column("seed_first"), seed_last = table.column("seed_last");
  std::vector<ScenarioTotalsRow> rows;
  for (size_t i = 0; i < table.rows.size(); ++i) {
    // An empty field is a value the suite did not have (no barrier was ever active).
    const auto number = [&](int col) {
      return table.rows.at(i, static_cast<size_t>(col)).empty() ? NAN : table.number(i, col);
    };
    const std::string name(table.rows.at(i, static_cast<size_t>(scenario)));
    const size_t dash = name.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == name.size()) {
      throw InputError(path, CsvTable::line_of(i), "scenario",
                       "\"" + name + "\" is not <course>-<controller>");
    }
    ScenarioTotalsRow row;
    row.course = name.substr(0, dash);
    row.controller = name.substr(dash + 1);
    row.runs = static_cast<int>(table.number(i, runs));
    row.passed = static_cast<int>(table.number(i, passed));
    row.touchdowns = static_cast<long>(table.number(i, touchdowns));
    row.within_tolerance = static_cast<long>(table.number(i, within));
    row.barrier_min = number(barrier_min);
    row.barrier_active_fraction = number(active);
    row.mean_torque_norm = number(torque);
    row.cost_of_transport = number(cot);
    row.seed_first = static_cast<std::int64_t>(table.number(i, seed_first));
    row.seed_last = static_cast<std::int64_t>(table.number(i, seed_last));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string ComparisonTableHtml(const std::vector<ScenarioTotalsRow>& rows) {
  std::vector<std::string> courses, controllers;
  std::map<std::pair<std::string, std::string>, const ScenarioTotalsRow*> cell;
  std::int64_t seed_first = 0, seed_last = 0;
  int runs_min = 0, runs_max = 0;
  for (const ScenarioTotalsRow& r : rows) {
    if (std::find(courses.begin(), courses.end(), r.course) == courses.end())
      courses.push_back(r.course);
    if (std::find(controllers.begin(), controllers.end(), r.controller) == controllers.end())
      controllers.push_back(r.controller);
    cell[{r.controller, r.course}] = &r;
    const bool first = &r == &rows.front();
    seed_first = first ? r.seed_first : std::min(seed_first, r.seed_first);
    seed_last = first ? r.seed_last : std::max(seed_last, r.seed_last);
    runs_min = first ? r.runs : std::min(runs_min, r.runs);
    runs_max = first ? r.runs : std::max(runs_max, r.runs);
  }
  std::stable_sort(controllers.begin(), controllers.end(),
                   [](const std::string& a, const std::string& b) {
                     return ControllerRank(a) < ControllerRank(b);
                   });
  std::ostringstream html;
  html << "<table id=\"comparison\">\n<caption style=\"text-align:left\">Seeds " << seed_first
       << "&ndash;" << seed_last << ", " << runs_min;
  if (runs_max != runs_min) html << "&ndash;" << runs_max;
  html << " runs per cell. pass: runs passing; inside: touchdowns within tolerance; min h: the "
          "lowest barrier value [mm]; active: share of single-support ticks with a binding "
          "barrier row; &#8214;u&#8214;: mean torque norm [N&middot;m]; CoT: cost of "
          "transport.</caption>\n<tr><th rowspan=\"2\">controller</th>";
  for (const std::string& course : courses) {
    html << "<th colspan=\"6\">" << EscapeMarkup(course) << "</th>";
  }
  html << "</tr>\n<tr>";
  for (size_t i = 0; i < courses.size(); ++i) {
    html << "<th>pass</th><th>inside</th><th>min h</th><th>active</th><th>&#8214;u&#8214;</th>"
            "<th>CoT</th>";
  }
  html << "</tr>\n";
  for (const std::string& controller : controllers) {
    html << "<tr><td>" << ControllerLabelFor(controller) << "</td>";
    for (const std::string& course : courses) {
      const auto it = cell.find({controller, course});
      if (it == cell.end()) {
        html << "<td colspan=\"6\">&mdash;</td>";
        continue;
      }
      const ScenarioTotalsRow& r = *it->second;
      html << "<td>" << r.passed << "/" << r.runs << "</td><td>" << r.within_tolerance << "/"
           << r.touchdowns << "</td><td>" << FormatOrDash("%.1f", r.barrier_min * 1000.0)
           << "</td><td>" << FormatOrDash("%.2f", r.barrier_active_fraction) << "</td><td>"
           << FormatOrDash("%.0f", r.mean_torque_norm) << "</td><td>"
           << FormatOrDash("%.2f", r.cost_of_transport) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

std::string DefaultComparisonPath() {
  return STONEWALK_SOURCE_DIR "/assets/eval/comparison_scenarios.csv";
}

}  // namespace stonewalk
