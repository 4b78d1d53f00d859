#include "core/json_file.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace stonewalk {
namespace {

// The library's message without its "[json.exception...] parse error at ...:" prefix.
std::string Detail(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  for (const char* start : {"syntax error", "number overflow", "invalid"}) {
    const size_t at = what.find(start);
    if (at != std::string::npos) return what.substr(at);
  }
  return what;
}

// Run-directory files nest a few levels; a deeper document is corrupt, and copying
// or printing one (recursive in nlohmann::json) could overflow the stack.
constexpr int kMaxDepth = 256;

// The line where `text` first nests deeper than kMaxDepth, or 0.
int LineTooDeep(const std::string& text) {
  int depth = 0, line = 1;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) return line;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return 0;
}

}  // namespace

nlohmann::json ReadJson(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory, expected a JSON file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (const int line = LineTooDeep(text)) {
    throw InputError(path, line, "",
                     "malformed JSON: nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the error; turn it into a line number.
    const size_t upto = std::min(text.size(), e.byte == 0 ? 0 : e.byte - 1);
    int line = 1;
    for (size_t i = 0; i < upto; ++i) line += text[i] == '\n';
    throw InputError(path, line, "", "malformed JSON: " + Detail(e));
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double (out_of_range.406) carries no position.
    throw InputError(path, 0, "", "malformed JSON: " + Detail(e));
  }
}

void WriteJson(const std::string& path, const nlohmann::json& value) {
  // Written beside the destination and renamed over it, so a failed write (a full
  // disk) leaves an earlier file as it was.
  const std::string staging = path + ".partial-" + std::to_string(getpid());
  {
    std::ofstream out(staging, std::ios::binary);
    // Invalid UTF-8 (a scenario file named in another encoding) is replaced, not fatal.
    out << value.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(staging, ec);
      throw std::runtime_error("cannot write " + path);
    }
  }
  std::filesystem::rename(staging, path);
}

}  // namespace stonewalk
