// The edge search of `stonewalk robustness` (suite/envelope_search.h) on predicates with a
// known edge: it ends one resolution apart across the edge, either side of `from`, in
// about log2 of the span's resolutions, and reports a limit that passes as no failure.
#include "suite/envelope_search.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stonewalk {
namespace {

TEST(EnvelopeSearch, EndsOneResolutionApartAcrossTheEdge) {
  for (double edge_at : {0.4, 3.0, 13.4, 57.9, 99.5}) {
    const Edge edge = FindEdge({0.0, 120.0, 1.0, 16.0}, [&](double j) { return j <= edge_at; });
    EXPECT_EQ(edge.passed, std::floor(edge_at)) << edge_at;
    ASSERT_TRUE(edge.failed.has_value());
    EXPECT_EQ(*edge.failed, std::floor(edge_at) + 1.0) << edge_at;
    EXPECT_LE(edge.trials, 2 * 7 + 1) << edge_at;  // doubling, then bisection: ~log2(120) each
  }
}

TEST(EnvelopeSearch, SearchesBelowTheNominalValueToo) {
  // Passing for scales ≥ 0.733, searched from 1 down to 0.5 at 0.01.
  const Edge edge = FindEdge({1.0, 0.5, 0.01, 0.5}, [](double s) { return s >= 0.733; });
  EXPECT_NEAR(edge.passed, 0.74, 1e-9);
  ASSERT_TRUE(edge.failed.has_value());
  EXPECT_NEAR(*edge.failed, 0.73, 1e-9);
}

TEST(EnvelopeSearch, ALimitThatPassesIsNoFailure) {
  int calls = 0;
  const Edge edge = FindEdge({1.0, 3.0, 0.01, 3.0}, [&](double) { return ++calls > 0; });
  EXPECT_EQ(edge.passed, 3.0);
  EXPECT_FALSE(edge.failed.has_value());
  EXPECT_EQ(edge.trials, 1);
  // A first failure right next to `from`: nothing beyond it passed.
  const Edge none = FindEdge({0.0, 10.0, 1.0, 1.0}, [](double) { return false; });
  EXPECT_EQ(none.passed, 0.0);
  EXPECT_EQ(none.failed.value_or(-1), 1.0);
  EXPECT_EQ(none.trials, 1);
}

}  // namespace
}  // namespace stonewalk
