// stones.json: the course as written into every run directory, so the report, the renderer
// and the checks can read the stones without regenerating them. Numbers are rounded to 1e-6
// and keys are sorted, so equal courses give equal bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "terrain/course.h"

namespace stonewalk::run_files {

// {"spec": {...}, "start_platform": {...}, "pit_floor_z", "bottom_z", "stones": [...]};
// each stone has index, foot, target, tolerance, top_z, top_polygon, center,
// half_size, target_length, target_width, plus support_polygon, merged_with and
// merged_with_platform (see course.h for the merge policy).
nlohmann::json StonesToJson(const terrain::Course& course);

// Reads what StonesToJson wrote; throws stonewalk::InputError naming file_for_errors
// and the offending key (e.g. "stones[3].top_polygon") on anything malformed.
terrain::Course StonesFromJson(const nlohmann::json& json, const std::string& file_for_errors);

// StonesToJson written to `path` (replaced only once complete).
void WriteStonesJson(const std::string& path, const terrain::Course& course);

// StonesFromJson of the file `path`, whose name the errors give.
terrain::Course ReadStonesJson(const std::string& path);

}  // namespace stonewalk::run_files
