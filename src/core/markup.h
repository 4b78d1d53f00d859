// Text for HTML and XML pages (the run report, the demo index, the suite's index and
// junit.xml).
#pragma once

#include <string>

namespace stonewalk {

// `text` with & < > " ' as character references: safe as element text and as a quoted
// attribute value alike.
std::string EscapeMarkup(const std::string& text);

// A <script> element that, once the page has loaded, marks each image data-loaded="yes" or
// "no" and the body with data-images and data-images-failed (what the headless-browser
// tests read back).
const char* ImageLoadProbeScript();

// `value` printed with a printf `format` for a page's table cell, or "&mdash;" when it is
// not finite (a figure the run did not have).
std::string FormatOrDash(const char* format, double value);

}  // namespace stonewalk
