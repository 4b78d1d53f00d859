#include "report/mathgl_output.h"

#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace stonewalk {
namespace {

// MathGL stamps every SVG with the time it was written.
void RemoveCreationDate(const std::string& svg_path) {
  std::string text;
  {
    std::ifstream in(svg_path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const size_t begin = text.find("<!--CreationDate:");
  if (begin == std::string::npos) return;
  size_t end = text.find("-->", begin);
  if (end == std::string::npos) return;
  end += 3;
  if (end < text.size() && text[end] == '\n') ++end;
  text.erase(begin, end - begin);
  std::ofstream(svg_path, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace

SingleThreadedOpenMp::SingleThreadedOpenMp() : previous_(omp_get_max_threads()) {
  omp_set_num_threads(1);
}

SingleThreadedOpenMp::~SingleThreadedOpenMp() { omp_set_num_threads(previous_); }

void SaveMathGlFigure(mglGraph& graph, const std::string& stem) {
  const std::string svg = stem + ".svg", png = stem + ".png";
  graph.WriteSVG(svg.c_str());
  RemoveCreationDate(svg);
  graph.WritePNG(png.c_str(), "", false);
  for (const auto& path : {svg, png}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) == 0)
      throw std::runtime_error("MathGL could not write " + path);
  }
}

}  // namespace stonewalk
