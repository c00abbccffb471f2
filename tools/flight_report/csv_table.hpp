#pragma once
// A CSV file with a header line, read whole; columns looked up by name. Quoted cells (RFC 4180)
// may hold commas; a line break inside quotes is not supported (the logger writes none).
#include <string>
#include <unordered_map>
#include <vector>

namespace pf::report {

class CsvTable {
 public:
  static CsvTable load(const std::string& path);  // throws std::runtime_error naming path and line
  std::size_t rows() const { return cells_.size(); }
  std::size_t column(const std::string& name) const;  // throws naming the file and the column
  double number(std::size_t row, std::size_t column) const;
  uint64_t integer(std::size_t row, std::size_t column) const;
  const std::string& text(std::size_t row, std::size_t column) const;

 private:
  std::string path_;
  std::unordered_map<std::string, std::size_t> columns_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace pf::report
