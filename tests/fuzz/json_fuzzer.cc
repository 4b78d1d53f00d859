// libFuzzer target: ReadJson on arbitrary bytes (a corrupted run.json or
// stones.json). An accepted document must survive WriteJson and read back equal.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/json_file.h"
#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stonewalk;
  static const std::string base =
      (std::filesystem::temp_directory_path() / ("stonewalk_fuzz_" + std::to_string(getpid())))
          .string();
  static const std::string path = base + ".json", copy = base + ".copy.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  try {
    const nlohmann::json value = ReadJson(path);
    WriteJson(copy, value);
    const nlohmann::json back = ReadJson(copy);
    // NaN cannot come from JSON text, so equality is exact.
    fuzz::Require(back == value, "write and read back", value.dump().substr(0, 200));
  } catch (const InputError& e) {
    fuzz::CheckInputError(e, text, path);
  }
  return 0;
}
