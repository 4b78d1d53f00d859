// Helpers shared by the report tests: scratch directories, the stonewalk binary,
// the links of an HTML page and "is this image blank".
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stonewalk::testing {

// A fresh, empty directory path under the system temp dir (not created).
std::string ScratchPath(const std::string& name);

struct Command {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs `command` through the shell and captures its exit status, stdout and stderr.
Command RunShell(const std::string& command);

// Runs $STONEWALK_BIN (set by stonewalk_test) with `args`.
Command RunStonewalk(const std::string& args);

// Every href="..." and src="..." of the page, in order.
std::vector<std::string> PageLinks(const std::string& html);

std::string ReadText(const std::string& path);

// Relative file names of every entry under `dir`, sorted, with file sizes and
// modification times, so two listings differ when anything was written.
std::vector<std::string> Listing(const std::string& dir);

// True when the image has at least `min_fraction` of its pixels different from its
// most common value (the background) and more than one grey level.
bool HasContent(const cv::Mat& image, double min_fraction);

}  // namespace stonewalk::testing
