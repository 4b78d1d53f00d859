#include "gait_files/gait_library.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

std::vector<double> ReadGrid(const nlohmann::json& root, const char* key, const std::string& path) {
  const auto it = root.find(key);
  if (it == root.end() || !it->is_array() || it->size() < 2) {
    throw InputError(path, 0, key, "expected an array of at least two numbers");
  }
  std::vector<double> grid;
  for (const auto& value : *it) {
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      throw InputError(path, 0, key, "expected finite numbers");
    if (!grid.empty() && value.get<double>() <= grid.back())
      throw InputError(path, 0, key, "must be strictly increasing");
    grid.push_back(value.get<double>());
  }
  return grid;
}

std::string NodeName(double length, double width) {
  char name[64];
  std::snprintf(name, sizeof name, "%.4f x %.4f m", length, width);
  return name;
}

// The cell of `grid` holding value and the weight of its upper end (0 at the lower end).
std::pair<size_t, double> Cell(const std::vector<double>& grid, double value) {
  size_t i = 0;
  while (i + 2 < grid.size() && value > grid[i + 1]) ++i;
  return {i, (value - grid[i]) / (grid[i + 1] - grid[i])};
}

// out = Σ w_k · x_k over the four corners, in place (sizes already equal).
template <typename Get, typename Value>
void Blend(const std::array<const GaitFile*, 4>& corners, const std::array<double, 4>& w, Get get,
           Value& out) {
  out = w[0] * get(*corners[0]);
  for (size_t k = 1; k < 4; ++k) out += w[k] * get(*corners[k]);
}

}  // namespace

bool GaitLibrary::Covers(double length, double width) const {
  constexpr double kSlack = 1e-9;
  return length >= step_lengths.front() - kSlack && length <= step_lengths.back() + kSlack &&
         width >= step_widths.front() - kSlack && width <= step_widths.back() + kSlack;
}

nlohmann::json GaitLibraryJson(const GaitLibraryBuild& build, const nlohmann::json& gaits,
                               const nlohmann::json& rejected) {
  return {{"format", "stonewalk-gait-library-1"},
          {"description",
           "HZD gaits over a grid of step length x width at one speed (stonewalk gait library); "
           "each entry is a gait file (stonewalk-gait-1)."},
          {"vd", build.vd},
          {"step_lengths", build.step_lengths},
          {"step_widths", build.step_widths},
          {"build",
           {{"wall_time_s", build.wall_time_s},
            {"gaits", gaits.size()},
            {"grid_nodes", build.step_lengths.size() * build.step_widths.size()},
            {"max_torso_lean", build.max_torso_lean},
            {"max_violation", build.max_violation},
            {"continuation", build.continuation},
            {"warm_start_barrier", build.warm_start_barrier}}},
          {"gaits", gaits},
          {"rejected", rejected}};
}

GaitLibrary ReadGaitLibrary(const std::string& path, const SoleSize& sole, int nq, int nv) {
  const nlohmann::json root = ReadJson(path);
  if (!root.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  if (root.value("format", std::string()) != "stonewalk-gait-library-1") {
    throw InputError(path, 0, "format", "expected stonewalk-gait-library-1");
  }
  GaitLibrary library;
  library.step_lengths = ReadGrid(root, "step_lengths", path);
  library.step_widths = ReadGrid(root, "step_widths", path);
  const auto gaits = root.find("gaits");
  if (gaits == root.end() || !gaits->is_array())
    throw InputError(path, 0, "gaits", "expected an array of gaits");
  const size_t widths = library.step_widths.size();
  std::vector<std::optional<GaitFile>> grid(library.step_lengths.size() * widths);
  auto index_of = [](const std::vector<double>& axis, double value) -> std::optional<size_t> {
    for (size_t i = 0; i < axis.size(); ++i) {
      if (std::abs(axis[i] - value) < 1e-3) return i;
    }
    return std::nullopt;
  };
  for (size_t k = 0; k < gaits->size(); ++k) {
    const std::string key = "gaits[" + std::to_string(k) + "]";
    GaitFile gait = ParseGait((*gaits)[k], path, key, sole, nq, nv);
    const auto i = index_of(library.step_lengths, gait.step_length);
    const auto j = index_of(library.step_widths, gait.step_width);
    if (!i || !j) {
      throw InputError(
          path, 0, key + ".achieved",
          "step " + NodeName(gait.step_length, gait.step_width) + " is not a grid node");
    }
    if (library.gaits.empty() && k == 0) library.vd = gait.reference.vd;
    if (std::abs(gait.reference.vd - library.vd) > 1e-9)
      throw InputError(path, 0, key + ".vd", "differs from gaits[0].vd");
    grid[*i * widths + *j] = std::move(gait);
  }
  // Every node present, with the first gait's node counts (interpolation blends node by node).
  const nlohmann::json rejected = root.value("rejected", nlohmann::json::array());
  for (size_t i = 0; i < library.step_lengths.size(); ++i) {
    for (size_t j = 0; j < widths; ++j) {
      if (grid[i * widths + j]) continue;
      std::string why;
      for (const auto& r : rejected) {
        if (std::abs(r.value("step_length", 0.0) - library.step_lengths[i]) < 1e-6 &&
            std::abs(r.value("step_width", 0.0) - library.step_widths[j]) < 1e-6) {
          why = " (left out when built: " + r.value("reason", std::string("no reason recorded")) +
                ")";
        }
      }
      throw InputError(path, 0, "gaits",
                       "no gait at grid node " +
                           NodeName(library.step_lengths[i], library.step_widths[j]) + why);
    }
  }
  for (auto& gait : grid) library.gaits.push_back(std::move(*gait));
  const GaitFile& first = library.gaits.front();
  for (size_t k = 1; k < library.gaits.size(); ++k) {
    for (size_t d = 0; d < 2; ++d) {
      if (library.gaits[k].nodes[d].t.size() != first.nodes[d].t.size()) {
        throw InputError(path, 0, "gaits", "the gaits have different node counts");
      }
    }
  }
  return library;
}

GaitBlend BlendFor(const GaitLibrary& library, double length, double width) {
  if (!library.Covers(length, width)) {
    throw std::out_of_range(
        "step " + NodeName(length, width) + " is outside the gait library's grid " +
        NodeName(library.step_lengths.front(), library.step_widths.front()) + " to " +
        NodeName(library.step_lengths.back(), library.step_widths.back()));
  }
  const auto [i, u] = Cell(library.step_lengths, length);
  const auto [j, v] = Cell(library.step_widths, width);
  const size_t widths = library.step_widths.size();
  GaitBlend blend;
  blend.gait = {i * widths + j, i * widths + j + 1, (i + 1) * widths + j, (i + 1) * widths + j + 1};
  blend.weight = {(1 - u) * (1 - v), (1 - u) * v, u * (1 - v), u * v};
  return blend;
}

void InterpolateGait(const GaitLibrary& library, const GaitBlend& blend, GaitFile* gait) {
  std::array<const GaitFile*, 4> c{};
  for (size_t k = 0; k < 4; ++k) c[k] = &library.gaits.at(blend.gait[k]);
  const std::array<double, 4>& w = blend.weight;
  gait->legs = c[0]->legs;
  gait->reference.phase = c[0]->reference.phase;
  Blend(
      c, w, [](const GaitFile& g) { return g.reference.vd; }, gait->reference.vd);
  Blend(
      c, w, [](const GaitFile& g) { return g.step_length; }, gait->step_length);
  Blend(
      c, w, [](const GaitFile& g) { return g.step_width; }, gait->step_width);
  Blend(
      c, w, [](const GaitFile& g) { return g.step_time; }, gait->step_time);
  Blend(
      c, w, [](const GaitFile& g) -> const Eigen::VectorXd& { return g.fixed_point_qpos; },
      gait->fixed_point_qpos);
  Blend(
      c, w, [](const GaitFile& g) -> const Eigen::VectorXd& { return g.fixed_point_qvel; },
      gait->fixed_point_qvel);
  for (size_t d = 0; d < 2; ++d) {
    DomainReference& ref = gait->reference.domains[d];
    Blend(
        c, w,
        [d](const GaitFile& g) -> const Eigen::MatrixXd& { return g.reference.domains[d].alpha; },
        ref.alpha);
    Blend(
        c, w, [d](const GaitFile& g) { return g.reference.domains[d].hip_start; }, ref.hip_start);
    Blend(
        c, w, [d](const GaitFile& g) { return g.reference.domains[d].hip_end; }, ref.hip_end);
    Blend(
        c, w, [d](const GaitFile& g) { return g.reference.domains[d].duration; }, ref.duration);
    GaitNodes& nodes = gait->nodes[d];
    for (size_t k = 0; k < nodes.t.size(); ++k) {
      Blend(
          c, w, [d, k](const GaitFile& g) { return g.nodes[d].t[k]; }, nodes.t[k]);
      Blend(
          c, w, [d, k](const GaitFile& g) -> const Eigen::VectorXd& { return g.nodes[d].qpos[k]; },
          nodes.qpos[k]);
      Blend(
          c, w, [d, k](const GaitFile& g) -> const Eigen::VectorXd& { return g.nodes[d].qvel[k]; },
          nodes.qvel[k]);
      Blend(
          c, w,
          [d, k](const GaitFile& g) -> const Eigen::VectorXd& { return g.nodes[d].wrench[k]; },
          nodes.wrench[k]);
    }
  }
  // The base quaternions (qpos 3..6 of the free joint, MuJoCo's layout) back to unit length.
  auto normalise = [](Eigen::VectorXd& qpos) { qpos.segment<4>(3).normalize(); };
  normalise(gait->fixed_point_qpos);
  for (GaitNodes& nodes : gait->nodes) {
    for (Eigen::VectorXd& qpos : nodes.qpos) normalise(qpos);
  }
}

std::string DefaultGaitLibraryPath() {
  return STONEWALK_SOURCE_DIR "/models/durus/gait_library.json";
}

}  // namespace stonewalk
