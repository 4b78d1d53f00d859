// Errors a user causes (a bad scenario file, a corrupted run directory, a bad flag).
// The command line maps InputError to exit status 2; its message always names the
// file, the line (0 when the format has no lines) and the offending key or column.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace stonewalk {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, std::string what)
      : std::runtime_error(Format(file, line, key, what)),
        file_(std::move(file)),
        line_(line),
        key_(std::move(key)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& key,
                            const std::string& what) {
    std::string out = file.empty() ? std::string("<input>") : Printable(file);
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!key.empty()) out += Printable(key) + ": ";
    return out + Printable(what);
  }

  // The message stays one line of bounded length whatever bytes the input held:
  // control characters are escaped and an over-long part is cut.
  static std::string Printable(const std::string& text) {
    constexpr size_t kMaxPart = 400;
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (out.size() >= kMaxPart && (byte & 0xc0) != 0x80) return out + "...";
      if (c == '\n') {
        out += "\\n";
      } else if (byte < 0x20 || byte == 0x7f) {
        out += "\\x";
        out += kHex[byte >> 4];
        out += kHex[byte & 0xf];
      } else {
        out += c;
      }
    }
    return out;
  }

  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace stonewalk
