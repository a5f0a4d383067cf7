// A small CSV reader for the run files: a header line naming the columns,
// then one record a line, fields separated by commas (no quoting: the run
// files never quote). Every accessor names the file and line of a bad field.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gpsatt::eval {

class CsvTable {
 public:
  // Reads the whole file. Throws EvalError on a missing or empty file or a
  // record whose field count differs from the header's.
  static CsvTable read(const std::string& path);
  // Parses text as if it were the file `name` (for tests).
  static CsvTable parse(const std::string& name, const std::string& text);

  std::size_t rows() const { return records_.size(); }
  const std::string& name() const { return name_; }
  // Index of a column; throws EvalError (line 1) if the header lacks it.
  std::size_t column(const std::string& header) const;
  bool has_column(const std::string& header) const;
  // File line of record r (1-based; the header is line 1).
  long line(std::size_t r) const { return lines_[r]; }

  const std::string& text(std::size_t r, std::size_t c) const { return records_[r][c]; }
  // A finite real number; throws EvalError naming the line and column.
  double real(std::size_t r, std::size_t c) const;
  // An integer (written as digits, optional sign); throws EvalError.
  long integer(std::size_t r, std::size_t c) const;
  // 0 or 1 (also accepts true/false); throws EvalError.
  bool flag(std::size_t r, std::size_t c) const;

 private:
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> records_;
  std::vector<long> lines_;
};

}  // namespace gpsatt::eval
