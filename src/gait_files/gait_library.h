// The gait library file (format stonewalk-gait-library-1, models/durus/gait_library.json,
// built by `stonewalk gait library`, src/gait/gait_library.h): periodic HZD gaits on a grid
// of step length × step width, written (GaitLibraryJson) and read (ReadGaitLibrary) here,
// and the gait for any step inside the grid by bilinear interpolation of its neighbours.
//
// Every field the controller uses is interpolated with the same weights: the Bézier
// coefficients α of both domains, δp_hip at the domain boundaries, the durations and step
// time, the nodes (time, qpos, qvel, contact wrench; the base quaternion renormalised) and
// the fixed point. Bilinear interpolation reproduces every grid node exactly and is linear
// along each grid line, so a gait between two neighbours is their blend.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gait_files/gait_file.h"

namespace stonewalk {

struct GaitLibrary {
  std::vector<double> step_lengths;  // grid [m], strictly increasing
  std::vector<double> step_widths;   // grid [m], strictly increasing
  std::vector<GaitFile> gaits;       // at (i, j): gaits[i · step_widths.size() + j]
  double vd = 0.0;                   // every gait's speed [m/s]

  const GaitFile& at(size_t length_index, size_t width_index) const {
    return gaits[length_index * step_widths.size() + width_index];
  }
  bool Covers(double length, double width) const;
};

// Reads and checks a library file. InputError naming the file and the key for a format
// other than stonewalk-gait-library-1, a grid that is not strictly increasing, a grid node
// without a gait (the message says why it was left out when the file records it), a gait
// the gait-file checks reject (ParseGait, key "gaits[k]"), gaits of different sizes or
// speeds, or an achieved step more than 1 mm from its grid node.
GaitLibrary ReadGaitLibrary(const std::string& path, const SoleSize& sole, int nq, int nv);

// How a library was built, as its file records it.
struct GaitLibraryBuild {
  double vd = 0.0;                   // [m/s]
  std::vector<double> step_lengths;  // grid [m]
  std::vector<double> step_widths;   // grid [m]
  double wall_time_s = 0.0;          // optimisation wall time of the whole build [s]
  double max_torso_lean = 0.0;       // acceptance limits [rad], [SI]
  double max_violation = 0.0;
  bool continuation = false;        // warm starts from neighbours
  double warm_start_barrier = 0.0;  // IPOPT mu_init of the warm starts
};

// The library file: `gaits` (gait files, GaitFileJson) and the grid nodes left out,
// `rejected` (objects with step_length, step_width and reason).
nlohmann::json GaitLibraryJson(const GaitLibraryBuild& build, const nlohmann::json& gaits,
                               const nlohmann::json& rejected);

// The four grid gaits around a step and their bilinear weights (summing to 1).
struct GaitBlend {
  std::array<size_t, 4> gait{};  // indices into GaitLibrary::gaits
  std::array<double, 4> weight{};
};
// std::out_of_range outside the grid.
GaitBlend BlendFor(const GaitLibrary& library, double length, double width);

// The gait of `blend` into *gait; *gait must be one of the library's gaits or an earlier
// result (its sizes are kept, so this does not allocate).
void InterpolateGait(const GaitLibrary& library, const GaitBlend& blend, GaitFile* gait);

// The shipped library, models/durus/gait_library.json in the source tree.
std::string DefaultGaitLibraryPath();

}  // namespace stonewalk
