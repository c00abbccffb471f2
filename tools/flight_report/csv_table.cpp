#include "tools/flight_report/csv_table.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pf::report {
namespace {
// RFC 4180 cells: a quoted cell may hold commas and doubled quotes (the logger quotes free text).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  out.push_back(std::move(cell));
  return out;
}
}  // namespace

CsvTable CsvTable::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  CsvTable t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file (no header line)");
  const auto header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) t.columns_[header[i]] = i;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    auto cells = split(line);
    if (cells.size() < header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                               " cells, header has " + std::to_string(header.size()));
    }
    t.cells_.push_back(std::move(cells));
  }
  return t;
}

std::size_t CsvTable::column(const std::string& name) const {
  auto it = columns_.find(name);
  if (it == columns_.end()) throw std::runtime_error(path_ + ": no column '" + name + "'");
  return it->second;
}

double CsvTable::number(std::size_t row, std::size_t column) const {
  const std::string& s = cells_[row][column];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') {
    throw std::runtime_error(path_ + ":" + std::to_string(row + 2) + ": '" + s + "' is not a number");
  }
  return v;
}

const std::string& CsvTable::text(std::size_t row, std::size_t column) const { return cells_[row][column]; }

uint64_t CsvTable::integer(std::size_t row, std::size_t column) const {
  const std::string& s = cells_[row][column];
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || errno != 0) {
    throw std::runtime_error(path_ + ":" + std::to_string(row + 2) + ": '" + s + "' is not an integer");
  }
  return v;
}

}  // namespace pf::report
