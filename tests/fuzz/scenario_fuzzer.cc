// libFuzzer target: ParseScenario on arbitrary bytes. An accepted scenario must
// satisfy the ranges the parser promises (scenario.h, docs/method.md §7).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/scenario.h"
#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stonewalk;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = "fuzz.toml";
  try {
    const Scenario s = ParseScenario(text, file);
    const auto finite_in = [](double v, double lo, double hi) {
      return std::isfinite(v) && v >= lo && v <= hi;
    };
    fuzz::Require(s.walk.steps >= 1 && s.walk.steps <= 10000, "steps in range");
    fuzz::Require(finite_in(s.walk.speed, 0.05, 2.0), "speed in range");
    fuzz::Require(finite_in(s.terrain.tolerance, 1e-4, 0.1), "tolerance in range");
    fuzz::Require(s.terrain.length.min <= s.terrain.length.max, "length range ordered");
    fuzz::Require(s.terrain.width.min <= s.terrain.width.max, "width range ordered");
    fuzz::Require(
        s.terrain.targets.empty() || static_cast<size_t>(s.walk.steps) == s.terrain.targets.size(),
        "targets set the steps");
    for (const auto& t : s.terrain.targets) {
      fuzz::Require(std::isfinite(t[0]) && std::isfinite(t[1]), "targets finite");
    }
    fuzz::Require(s.render.width % 2 == 0 && s.render.height % 2 == 0, "even frame size");
    fuzz::Require(finite_in(s.render.fps, 1.0, 120.0), "fps in range");
    fuzz::Require(!s.name.empty() && s.name != "." && s.name != "..", "usable name");
    for (const Push& p : s.pushes) {
      fuzz::Require(finite_in(p.t, 0.0, 1e5) && finite_in(p.duration, 1e-3, 10.0), "push timing");
      for (double f : p.force) fuzz::Require(finite_in(f, -5000.0, 5000.0), "push force");
    }
    for (const Injection& i : s.injections) {
      fuzz::Require(finite_in(i.t, 0.0, 1e5), "injection time");
      fuzz::Require(i.state == "qpos" || i.state == "qvel", "injection state");
      fuzz::Require(i.index >= 0 && i.index <= 1000, "injection index");
    }
  } catch (const InputError& e) {
    fuzz::CheckInputError(e, text, file);
  }
  return 0;
}
