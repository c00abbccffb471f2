#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

#include "flight_table.hpp"

namespace pf::plot {

// Columns the flight CSV must provide.
inline constexpr std::array<std::string_view, 25> kCsvColumns = {
    "t",   "px",  "py",  "pz",  "mx",  "my",  "mz",  "pdx",  "pdy",  "pdz",  "qw",  "qx", "qy",
    "qz",  "qdw", "qdx", "qdy", "qdz", "fux", "fuy", "fuz",  "fth",  "taux", "tauy", "tauz"};

// Columns of the derived data file the gnuplot scripts read: the CSV's plotted columns with
// the quaternions replaced by their rotation vectors 2 ln q (r*) and 2 ln q_d (rd*).
inline constexpr std::array<std::string_view, 23> kDataColumns = {
    "t",   "px",  "py",  "pz",  "mx",   "my",   "mz",   "pdx", "pdy", "pdz", "fux", "fuy",
    "fuz", "fth", "taux", "tauy", "tauz", "rx",  "ry",   "rz",  "rdx", "rdy", "rdz"};

// gnuplot's 1-based column number of a derived-data column; a typo fails to compile.
consteval int data_column(std::string_view name) {
  for (std::size_t i = 0; i < kDataColumns.size(); ++i) {
    if (kDataColumns[i] == name) return static_cast<int>(i) + 1;
  }
  throw "unknown derived data column";
}

// Beyond this many rows every n-th row is plotted: gnuplot time grows with points, and a
// 1000 px figure cannot show more detail anyway.
inline constexpr std::size_t kMaxPlottedRows = 5000;

struct PlotData {
  std::vector<std::array<double, kDataColumns.size()>> rows;
  std::size_t source_rows = 0;
  std::size_t stride = 1;
  bool measured_differs = false;  // measured position is worth drawing (noise or delay)
  // Finite min/max per derived column over the plotted rows; NaN when a column has none.
  std::array<std::array<double, 2>, kDataColumns.size()> column_range{};
};

PlotData derive_plot_data(const FlightTable& table);

void write_plot_data(const PlotData& data, const std::filesystem::path& file,
                     const std::filesystem::path& source_csv);

}  // namespace pf::plot
