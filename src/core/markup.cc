#include "core/markup.h"

#include <cmath>
#include <cstdio>

namespace stonewalk {

std::string EscapeMarkup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

const char* ImageLoadProbeScript() {
  return "<script>\n"
         "window.addEventListener('load', function () {\n"
         "  var failed = 0;\n"
         "  for (var i = 0; i < document.images.length; i++) {\n"
         "    var img = document.images[i];\n"
         "    var ok = img.complete && img.naturalWidth > 0;\n"
         "    img.setAttribute('data-loaded', ok ? 'yes' : 'no');\n"
         "    if (!ok) failed++;\n"
         "  }\n"
         "  document.body.setAttribute('data-images', String(document.images.length));\n"
         "  document.body.setAttribute('data-images-failed', String(failed));\n"
         "});\n"
         "</script>\n";
}

std::string FormatOrDash(const char* format, double value) {
  if (!std::isfinite(value)) return "&mdash;";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace stonewalk
