// Reading and writing the run directory's JSON files (run.json, stones.json, gaits).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace stonewalk {

// Parses a JSON file; throws InputError naming the file and, for a syntax error,
// the line of the error.
nlohmann::json ReadJson(const std::string& path);

// Writes pretty-printed JSON (2-space indent, trailing newline); the file is replaced
// only once it is complete.
void WriteJson(const std::string& path, const nlohmann::json& value);

}  // namespace stonewalk
