// What every MathGL figure of the report needs around its drawing: a single-threaded
// OpenMP team while it draws, and writing <stem>.svg and <stem>.png with the SVG's time
// stamp removed (so equal data give equal bytes).
#pragma once

#include <mgl2/mgl.h>

#include <string>

namespace stonewalk {

// MathGL draws in OpenMP loops whose idle workers spin, costing more CPU than they save
// on these plots; while one of these lives, this thread's OpenMP team is one thread, and
// the previous size comes back afterwards.
class SingleThreadedOpenMp {
 public:
  SingleThreadedOpenMp();
  ~SingleThreadedOpenMp();
  SingleThreadedOpenMp(const SingleThreadedOpenMp&) = delete;
  SingleThreadedOpenMp& operator=(const SingleThreadedOpenMp&) = delete;

 private:
  int previous_;
};

// Writes graph as <stem>.svg (without MathGL's CreationDate comment) and <stem>.png
// (opaque). Throws std::runtime_error when either file is missing or empty afterwards.
void SaveMathGlFigure(mglGraph& graph, const std::string& stem);

}  // namespace stonewalk
