#include "core/json_file.h"

#include <fstream>
#include <sstream>

#include "core/error.h"

namespace stonewalk {

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the error; turn it into a line number.
    const size_t upto = std::min(text.size(), e.byte == 0 ? 0 : e.byte - 1);
    int line = 1;
    for (size_t i = 0; i < upto; ++i) line += text[i] == '\n';
    throw InputError(path, line, "", "malformed JSON");
  }
}

void WriteJson(const std::string& path, const nlohmann::json& value) {
  std::ofstream out(path, std::ios::binary);
  out << value.dump(2) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace stonewalk
