// The paper's three stepping-stone cases over their full 30 steps on seeds 21–30, under
// the planned reference with its barriers (ctest label `long`): every regression recorded
// so far showed only at steps 15–29, past the 12-step courses of stepping_stones_test.cc.
// Each run is checked by the criteria of run_checks.h.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <tuple>

#include "core/scenario.h"
#include "run_checks.h"

namespace stonewalk {
namespace {

constexpr int kCourseSteps = 30;

class SteppingStonesLong : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(SteppingStonesLong, ThirtyStepsLandOnTheirStones) {
  const auto& [course, seed] = GetParam();
  Scenario scenario = LoadScenario(course);
  scenario.terrain.seed = static_cast<std::uint64_t>(seed);
  test::ExpectEveryStepOnItsStone(scenario, course + "-seed" + std::to_string(seed), kCourseSteps);
}

INSTANTIATE_TEST_SUITE_P(Seeds21To30, SteppingStonesLong,
                         ::testing::Combine(::testing::Values(std::string("case1"),
                                                              std::string("case2"),
                                                              std::string("case3")),
                                            ::testing::Range(21, 31)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_seed" +
                                  std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace stonewalk
