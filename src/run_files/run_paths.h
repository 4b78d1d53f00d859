// The names of the files in a run directory, shared by the run loop that writes them and
// the readers (render, report, suite).
#pragma once

#include <string>

namespace stonewalk::run_files {

inline constexpr const char* kSceneXml = "scene.xml";
inline constexpr const char* kStonesJson = "stones.json";
inline constexpr const char* kCourseGlb = "course.glb";
inline constexpr const char* kTraceCsv = "trace.csv";
inline constexpr const char* kTimingCsv = "timing.csv";
inline constexpr const char* kStepsCsv = "steps.csv";
inline constexpr const char* kRunJson = "run.json";

// The path of file `name` in run directory `dir`.
std::string RunFilePath(const std::string& dir, const char* name);

}  // namespace stonewalk::run_files
