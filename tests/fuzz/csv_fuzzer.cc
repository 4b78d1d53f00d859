// libFuzzer target: ReadCsv on arbitrary bytes (a corrupted trace.csv or steps.csv),
// then every cell through CsvTable::number. Accepted tables are rectangular.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/csv.h"
#include "core/error.h"
#include "fuzz_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace stonewalk;
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("stonewalk_fuzz_" + std::to_string(getpid()) + ".csv"))
                                      .string();
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  try {
    const CsvTable table = ReadCsv(path);
    fuzz::Require(!table.header.empty(), "a header");
    for (size_t r = 0; r < table.rows.size(); ++r) {
      fuzz::Require(table.rows[r].size() == table.header.size(), "rectangular");
      for (size_t c = 0; c < table.header.size(); ++c) {
        try {
          table.number(r, static_cast<int>(c));
        } catch (const InputError& e) {
          fuzz::CheckInputError(e, text, path);
          fuzz::Require(e.key() == table.header[c], "cell error names its column", e.what());
        }
      }
    }
    for (const auto& name : table.header) fuzz::Require(table.has_column(name), "columns found");
  } catch (const InputError& e) {
    fuzz::CheckInputError(e, text, path);
  }
  return 0;
}
