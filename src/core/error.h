// Errors a user causes (a bad scenario file, a corrupted run directory, a bad flag).
// The command line maps InputError to exit status 2; its message always names the
// file, the line (0 when the format has no lines) and the offending key or column.
#pragma once

#include <stdexcept>
#include <string>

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
    std::string out = file.empty() ? std::string("<input>") : file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!key.empty()) out += key + ": ";
    return out + what;
  }

  std::string file_;
  int line_;
  std::string key_;
};

}  // namespace stonewalk
