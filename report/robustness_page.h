// The pages of `stonewalk robustness`: the summary over seeds added to robustness.json, the
// polar figure of the impulse survived per push direction and phase beside the pendulum's
// bound (envelope.svg, envelope.png, drawn with MathGL), and index.html with the envelope
// and the mismatch ranges as tables.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stonewalk {

// `doc` (robustness.json as the command builds it: "pushes" per seed, direction and phase;
// "mismatch" per seed, key and side) with "envelope" (per direction and phase over the
// seeds: the least impulse survived, the least bound and the least survived/bound),
// "by_direction" (the same, least over the phases) and "mismatch_ranges" (per key the
// range that passed on every seed) added.
nlohmann::json SummariseRobustness(const nlohmann::json& doc);

// The polar figure: per phase a closed line of the impulse survived over the directions
// (solid, with markers) and of the bound (dashed, the same colour). survived[p][d] and
// bound[p][d] for phases[p] and directions_deg[d]. Writes <stem>.svg and <stem>.png.
void PlotRobustnessEnvelope(const std::vector<double>& directions_deg,
                            const std::vector<double>& phases,
                            const std::vector<std::vector<double>>& survived,
                            const std::vector<std::vector<double>>& bound, const std::string& stem);

// envelope.svg, envelope.png and index.html into `dir` from a summarised document.
void WriteRobustnessPage(const std::string& dir, const nlohmann::json& doc);

}  // namespace stonewalk
