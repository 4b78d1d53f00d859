// Writes the render fixture run (render_fixture.h): `render_fixture OUT_DIR [SEED]`.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "tests/render/render_fixture.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: render_fixture OUT_DIR [SEED]\n");
    return 2;
  }
  try {
    stonewalk::testing::FixtureSpec spec;
    if (argc == 3) spec.seed = std::strtoull(argv[2], nullptr, 10);
    const int touchdowns = stonewalk::testing::WriteFixtureRun(argv[1], spec);
    std::printf("%s: fixture run, seed %llu, %d touchdowns\n", argv[1],
                static_cast<unsigned long long>(spec.seed), touchdowns);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "render_fixture: %s\n", error.what());
    return 3;
  }
}
