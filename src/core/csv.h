// Reading and writing the run directory's CSV files (trace.csv, steps.csv).
// The reader is strict: every row must have the header's column count, and a value
// read as a number must be one; errors name the file, line and column.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace stonewalk {

// The data rows of a CSV file: their fields in one text, each followed by a separator,
// and where each field starts. (A string per field made a 13 MB trace.csv take about
// 60 MB of memory; this takes about 22 MB.)
class CsvRows {
 public:
  // One row; row[col] is the text of its field col, as the file has it.
  class Row {
   public:
    Row(const CsvRows& rows, size_t first) : rows_(rows), first_(first) {}
    std::string_view operator[](size_t col) const { return rows_.field(first_ + col); }
    size_t size() const { return rows_.columns_; }

   private:
    const CsvRows& rows_;
    size_t first_;  // index of the row's first field
  };

  CsvRows() = default;
  explicit CsvRows(size_t columns) : columns_(columns) {}

  size_t size() const { return columns_ == 0 ? 0 : (starts_.size() - 1) / columns_; }
  bool empty() const { return size() == 0; }
  Row operator[](size_t row) const { return Row(*this, row * columns_); }
  // Field col of row; throws std::out_of_range outside the table.
  std::string_view at(size_t row, size_t col) const;
  // Appends a line of comma-separated fields, as many as the columns.
  void Append(std::string_view line);

 private:
  std::string_view field(size_t index) const {
    return std::string_view(text_).substr(starts_[index], starts_[index + 1] - starts_[index] - 1);
  }

  size_t columns_ = 0;
  std::string text_;
  std::vector<size_t> starts_ = {0};  // field i is text_[starts_[i], starts_[i + 1] - 1)
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  CsvRows rows;

  // Index of a column; throws InputError naming the file and the column if absent.
  int column(const std::string& name) const;
  // True when the header has this column.
  bool has_column(const std::string& name) const;
  // The value at (row, col) parsed as a double ("nan"/"inf" allowed); throws
  // InputError naming file:line:column when it is not a number.
  double number(size_t row, int col) const;
  // The same for a whole column.
  std::vector<double> numbers(const std::string& name) const;
  // The line in the file of a data row (the header is line 1).
  static int line_of(size_t row) { return static_cast<int>(row) + 2; }
};

// Reads a comma-separated file with a header line; throws InputError on a missing
// file, an empty file, or a row whose column count differs from the header's.
CsvTable ReadCsv(const std::string& path);

// The number a reader of a CsvWriter file gets back for `value` (its %.9g digits
// parsed again; NaN and infinities unchanged). Lets a consumer of live values see
// exactly what a later reader of the file will.
double AsWritten(double value);

// Appends rows to a CSV file with a fixed number format (%.9g), so equal inputs give
// byte-identical files; each row is formatted in memory and written at once. Not
// thread-safe; one writer per file. A failed write (a full disk) throws from close(),
// with the system's reason.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  void field(double value);
  void field(const char* text);
  void field(const std::string& text) { field(text.c_str()); }
  void end_row();
  void close();

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::string path_;
  std::string line_;  // the row being formatted
  bool row_started_ = false;
  int write_errno_ = 0;  // errno of the first failed write, 0 while none failed
};

}  // namespace stonewalk
