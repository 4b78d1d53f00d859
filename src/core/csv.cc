#include "core/csv.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "core/error.h"

namespace stonewalk {
namespace {

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

// %.9g of a finite value (std::to_chars gives printf's digits without its cost).
void AppendNumber(std::string& out, double value) {
  char text[32];
  const auto result =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::general, 9);
  out.append(text, result.ptr);
}

}  // namespace

std::string_view CsvRows::at(size_t row, size_t col) const {
  if (row >= size() || col >= columns_) throw std::out_of_range("CsvRows::at");
  return (*this)[row][col];
}

void CsvRows::Append(std::string_view line) {
  // The previous row's end is this row's first field's start: one more start per comma,
  // and the row's end after the separator that closes its last field.
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == ',') starts_.push_back(text_.size() + i + 1);
  }
  text_.append(line);
  text_ += ',';
  starts_.push_back(text_.size());
}

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw InputError(path, 1, name, "missing column");
}

bool CsvTable::has_column(const std::string& name) const {
  for (const auto& h : header) {
    if (h == name) return true;
  }
  return false;
}

double CsvTable::number(size_t row, int col) const {
  const std::string_view text = rows.at(row, static_cast<size_t>(col));
  const char* begin = text.data();
  char* end = nullptr;
  errno = 0;
  // strtod stops at the separator after the field, if not before.
  const double value = std::strtod(begin, &end);
  // ERANGE on underflow still gives the nearest (subnormal or zero) value, which %.9g
  // writes for tiny velocities; only an overflow is not a number of the file.
  const bool overflow = errno == ERANGE && std::isinf(value);
  if (text.empty() || end != begin + text.size() || overflow) {
    throw InputError(path, line_of(row), header[static_cast<size_t>(col)],
                     "expected a number, found '" + std::string(text) + "'");
  }
  return value;
}

std::vector<double> CsvTable::numbers(const std::string& name) const {
  const int col = column(name);
  std::vector<double> out(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) out[r] = number(r, col);
  return out;
}

CsvTable ReadCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory, expected a CSV file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      table.header = SplitLine(line);
      for (size_t i = 0; i < table.header.size(); ++i) {
        for (size_t j = 0; j < i; ++j) {
          if (table.header[i] == table.header[j]) {
            throw InputError(path, 1, table.header[i], "duplicate column");
          }
        }
      }
      table.rows = CsvRows(table.header.size());
      continue;
    }
    if (line.empty()) continue;
    const size_t fields = 1 + static_cast<size_t>(std::count(line.begin(), line.end(), ','));
    if (fields != table.header.size()) {
      throw InputError(path, line_number, "",
                       "expected " + std::to_string(table.header.size()) + " columns, found " +
                           std::to_string(fields));
    }
    table.rows.Append(line);
  }
  if (line_number == 0 || table.header.empty() || table.header[0].empty()) {
    throw InputError(path, 1, "", "empty file or missing header");
  }
  return table;
}

double AsWritten(double value) {
  if (!std::isfinite(value)) return value;
  std::string text;
  AppendNumber(text, value);
  return std::strtod(text.c_str(), nullptr);  // as CsvTable::number reads it
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : file_(std::fopen(path.c_str(), "wb")), path_(path) {
  if (!file_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  for (const auto& name : header) field(name);
  end_row();
}

void CsvWriter::field(double value) {
  if (row_started_) line_ += ',';
  if (std::isnan(value)) {
    line_ += "nan";
  } else if (std::isinf(value)) {
    line_ += value > 0 ? "inf" : "-inf";
  } else {
    AppendNumber(line_, value);
  }
  row_started_ = true;
}

void CsvWriter::field(const char* text) {
  if (row_started_) line_ += ',';
  line_ += text;
  row_started_ = true;
}

void CsvWriter::end_row() {
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_.get()) != line_.size() &&
      write_errno_ == 0) {
    write_errno_ = errno;
  }
  line_.clear();  // keeps its capacity: no allocation per row
  row_started_ = false;
}

void CsvWriter::close() {
  if (!file_) return;
  if (std::fflush(file_.get()) != 0 && write_errno_ == 0) write_errno_ = errno;
  file_.reset();
  if (write_errno_ != 0) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(write_errno_));
  }
}

}  // namespace stonewalk
