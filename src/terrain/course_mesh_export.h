// The course as one glTF 2.0 binary (.glb) for viewers and offline renderers: the
// start platform and every stone as a flat-shaded prism, one node each (named like the
// MJCF geoms), coloured like the MJCF materials. glTF is +Y up, so the root node turns
// the course's +Z-up frame into it (x stays forward).
#pragma once

#include <string>

#include "terrain/course.h"

namespace stonewalk::terrain {

// Writes `path` through assimp's "glb2" exporter; equal courses give equal bytes.
// Throws std::runtime_error when assimp cannot write the file.
void ExportCourseGlb(const Course& course, const std::string& path);

}  // namespace stonewalk::terrain
