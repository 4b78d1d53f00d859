// The run's HTML report and the demo's index page. Both are self-contained pages
// with relative links (figures, strip, video), so a run directory can be moved or
// served as it is. Inputs are read and validated before anything is written, and
// outputs are staged and renamed into place, so bad input or a failure leaves no
// partial report and an old report stays as it was.
#pragma once

#include <string>
#include <vector>

#include "report/comparison_table.h"

namespace stonewalk {

// Writes run_dir/figures/ (SVG and PNG of every figure) and run_dir/report.html from
// the run's trace.csv, steps.csv, stones.json and run.json. The page shows strip.png and
// video.mp4 where they exist, or, with `media_to_come`, where the caller writes them
// before the run directory is complete. Throws InputError on a missing or malformed input
// file.
void WriteRunReport(const std::string& run_dir, bool media_to_come = false);

// Writes out_dir/index.html linking each run's report.html, with a summary table
// next to the paper's ranges and results (docs/method.md §1), and the controllers
// compared on the held-out seeds from `comparison_csv` (a suite's scenarios.csv; a note
// in its place when the file is missing). Run i is the directory out_dir/run_names[i]
// (e.g. "flat", "case1"); an absolute name is used as it is. Throws InputError like
// WriteRunReport for any run's files, and for a malformed comparison_csv.
void WriteDemoIndex(const std::string& out_dir, const std::vector<std::string>& run_names,
                    const std::string& comparison_csv = DefaultComparisonPath());

}  // namespace stonewalk
