// Small order statistics over series that may hold NaN (a value the run could not
// compute at a tick); NaN entries are skipped, an all-NaN series gives NaN. One
// definition for run.json, the report's figures and `stonewalk bench`, so their
// medians and 99th percentiles agree.
#pragma once

#include <vector>

namespace stonewalk {

// Percentile with linear interpolation between order statistics, p in [0, 1]
// (p = 0.5 is the median).
double Percentile(std::vector<double> values, double p);
double FiniteMin(const std::vector<double>& values);
double FiniteMax(const std::vector<double>& values);

}  // namespace stonewalk
