// Text for HTML and XML pages (the run report, the demo index, the suite's index and
// junit.xml).
#pragma once

#include <string>

namespace stonewalk {

// `text` with & < > " ' as character references: safe as element text and as a quoted
// attribute value alike.
std::string EscapeMarkup(const std::string& text);

}  // namespace stonewalk
