// The built-in scenarios, embedded at build time from assets/scenarios/*.toml.
#pragma once

#include <string>

namespace stonewalk {

// The TOML text of a built-in scenario, or nullptr for an unknown name.
const char* BuiltinScenarioText(const char* name);
inline const char* BuiltinScenarioText(const std::string& name) {
  return BuiltinScenarioText(name.c_str());
}

}  // namespace stonewalk
