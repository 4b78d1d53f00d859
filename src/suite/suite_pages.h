// The files a suite writes beside its run directories, all made from summary.json
// alone (so `suite merge` writes the same ones): summary.json, summary.csv (a row per
// run), scenarios.csv (a row per scenario: its totals in summary.json), junit.xml (a
// testcase per run; a failing run has a failure element with its reason, step and time)
// and index.html (pass/fail table with strip thumbnails, links to each run's report and
// video, the pass-rate and placement-error figures, and the scenarios' totals).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace stonewalk {

std::string SummaryCsv(const nlohmann::json& summary);
std::string ScenariosCsv(const nlohmann::json& summary);
std::string JunitXml(const nlohmann::json& summary);
std::string SuiteIndexHtml(const nlohmann::json& summary);

// Writes the five files into out_dir (which must exist), each replacing an old one
// only once it is complete.
void WriteSuitePages(const std::string& out_dir, const nlohmann::json& summary);

// "<reason> (step S, t = T s)": the failure as junit.xml and the terminal give it.
std::string FailureText(const nlohmann::json& failure);

}  // namespace stonewalk
