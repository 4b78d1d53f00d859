#include "test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace stonewalk::testing {
namespace fs = std::filesystem;

std::string ScratchPath(const std::string& name) {
  const fs::path path =
      fs::temp_directory_path() / ("stonewalk_report_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(path);
  return path.string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

Command RunShell(const std::string& command) {
  static int counter = 0;
  const std::string stem = ScratchPath("cmd" + std::to_string(counter++));
  const std::string full = "(" + command + ") >" + stem + ".out 2>" + stem + ".err";
  const int raw = std::system(full.c_str());
  Command result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = ReadText(stem + ".out");
  result.err = ReadText(stem + ".err");
  fs::remove(stem + ".out");
  fs::remove(stem + ".err");
  return result;
}

Command RunStonewalk(const std::string& args) {
  const char* bin = std::getenv("STONEWALK_BIN");
  if (bin == nullptr) throw std::runtime_error("STONEWALK_BIN is not set");
  return RunShell(std::string("'") + bin + "' " + args);
}

std::vector<std::string> PageLinks(const std::string& html) {
  const std::regex attribute(R"re(\b(?:href|src)\s*=\s*"([^"]*)")re");
  std::vector<std::string> links;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attribute);
       it != std::sregex_iterator(); ++it) {
    links.push_back((*it)[1].str());
  }
  return links;
}

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    std::ostringstream line;
    line << fs::relative(entry.path(), dir).generic_string();
    if (entry.is_regular_file()) {
      line << " " << entry.file_size() << " " << entry.last_write_time().time_since_epoch().count();
    }
    out.push_back(line.str());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool HasContent(const cv::Mat& image, double min_fraction) {
  if (image.empty()) return false;
  cv::Mat grey;
  if (image.channels() == 1) {
    grey = image;
  } else {
    cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  int histogram[256] = {};
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) ++histogram[grey.at<unsigned char>(r, c)];
  }
  const int background = static_cast<int>(std::max_element(histogram, histogram + 256) - histogram);
  const double total = static_cast<double>(grey.total());
  const double other = (total - histogram[background]) / total;
  const int levels =
      static_cast<int>(std::count_if(histogram, histogram + 256, [](int n) { return n > 0; }));
  return other >= min_fraction && levels > 1;
}

}  // namespace stonewalk::testing
