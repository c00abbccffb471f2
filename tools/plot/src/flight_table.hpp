#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pf::plot {

// The numeric columns of a flight CSV that a caller asked for, in the order asked.
struct FlightTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[i][row]

  std::size_t row_count() const { return columns.empty() ? 0 : columns.front().size(); }
  const std::vector<double>& column(std::string_view name) const;
};

// Reads only the named columns (any order in the file; other columns are not parsed, so they
// may hold text). Throws std::runtime_error naming the file, and the line and column where a
// value is bad, or the missing column.
FlightTable read_flight_csv(const std::filesystem::path& csv,
                            const std::vector<std::string>& wanted_columns);

}  // namespace pf::plot
