// The paper's four step distributions (docs/method.md §1) as course specs for the terrain tests.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "terrain/course.h"

namespace stonewalk::terrain::testing {

struct NamedSpec {
  std::string name;
  CourseSpec spec;
};

inline CourseSpec PaperSpec(Range length, Range width, std::uint64_t seed, int steps = 30) {
  CourseSpec spec;
  spec.seed = seed;
  spec.steps = steps;
  spec.tolerance = 0.025;
  spec.length = length;
  spec.width = width;
  return spec;
}

inline std::array<NamedSpec, 4> PaperCases(std::uint64_t seed, int steps = 30) {
  return {{{"flat", PaperSpec({0.366, 0.366}, {0.233, 0.233}, seed, steps)},
           {"case1", PaperSpec({0.22, 0.50}, {0.233, 0.233}, seed, steps)},
           {"case2", PaperSpec({0.366, 0.366}, {0.12, 0.33}, seed, steps)},
           {"case3", PaperSpec({0.24, 0.47}, {0.20, 0.33}, seed, steps)}}};
}

}  // namespace stonewalk::terrain::testing
