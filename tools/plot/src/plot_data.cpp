#include "plot_data.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "plot/flight_plots.hpp"

namespace pf::plot {
namespace {

// Below this, measured and true position count as identical (CSV round-off).
constexpr double kMeasuredSameTolerance_m = 1e-9;

std::vector<std::size_t> plotted_row_indices(std::size_t rows, std::size_t stride) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < rows; i += stride) indices.push_back(i);
  // Keep the final state in view: it is where the flight ended, diverged or landed.
  if (indices.back() != rows - 1) indices.push_back(rows - 1);
  return indices;
}

bool measured_differs_from_true(const FlightTable& table) {
  static constexpr std::array<std::array<std::string_view, 2>, 3> pairs = {
      {{"px", "mx"}, {"py", "my"}, {"pz", "mz"}}};
  for (const auto& [true_name, measured_name] : pairs) {
    const auto& truth = table.column(true_name);
    const auto& measured = table.column(measured_name);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (std::abs(truth[i] - measured[i]) > kMeasuredSameTolerance_m) return true;
    }
  }
  return false;
}

}  // namespace

PlotData derive_plot_data(const FlightTable& table) {
  PlotData data;
  data.source_rows = table.row_count();
  data.stride = (data.source_rows + kMaxPlottedRows - 1) / kMaxPlottedRows;
  if (data.stride == 0) data.stride = 1;
  data.measured_differs = measured_differs_from_true(table);

  const auto& qw = table.column("qw");
  const auto& qx = table.column("qx");
  const auto& qy = table.column("qy");
  const auto& qz = table.column("qz");
  const auto& qdw = table.column("qdw");
  const auto& qdx = table.column("qdx");
  const auto& qdy = table.column("qdy");
  const auto& qdz = table.column("qdz");

  // Resolve names once: the loop below may run 5000 x 23 times.
  std::array<const std::vector<double>*, kDataColumns.size()> source_column{};
  for (std::size_t c = 0; c < kDataColumns.size(); ++c) {
    const std::string_view name = kDataColumns[c];
    const bool is_rotation_vector = name[0] == 'r';
    source_column[c] = is_rotation_vector ? nullptr : &table.column(name);
  }

  for (const std::size_t i : plotted_row_indices(data.source_rows, data.stride)) {
    std::array<double, kDataColumns.size()> row{};
    const auto attitude = rotation_vector(qw[i], qx[i], qy[i], qz[i]);
    const auto desired = rotation_vector(qdw[i], qdx[i], qdy[i], qdz[i]);
    for (std::size_t c = 0; c < kDataColumns.size(); ++c) {
      const std::string_view name = kDataColumns[c];
      const std::size_t axis = static_cast<std::size_t>(name.back() - 'x');
      if (source_column[c] != nullptr) {
        row[c] = (*source_column[c])[i];
      } else if (name.substr(0, 2) == "rd") {
        row[c] = desired[axis];
      } else {
        row[c] = attitude[axis];
      }
    }
    data.rows.push_back(row);
  }

  for (std::size_t c = 0; c < kDataColumns.size(); ++c) {
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (const auto& row : data.rows) {
      if (!std::isfinite(row[c])) continue;
      low = std::min(low, row[c]);
      high = std::max(high, row[c]);
    }
    const double none = std::numeric_limits<double>::quiet_NaN();
    data.column_range[c] = low <= high ? std::array<double, 2>{low, high}
                                       : std::array<double, 2>{none, none};
  }
  return data;
}

void write_plot_data(const PlotData& data, const std::filesystem::path& file,
                     const std::filesystem::path& source_csv) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write plot data file '" + file.string() + "'");
  out << "# derived from " << source_csv.string() << ": " << data.rows.size() << " of "
      << data.source_rows << " rows (every " << data.stride
      << ". row plus the last); r* = 2 ln q, rd* = 2 ln q_d [rad]\n#";
  for (const std::string_view name : kDataColumns) out << ' ' << name;
  out << '\n';

  char buffer[32];
  for (const auto& row : data.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c != 0) out << ' ';
      if (!std::isfinite(row[c])) {
        // gnuplot skips NaN points, so a diverged flight still plots its finite part.
        out << "NaN";
        continue;
      }
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, row[c],
                                        std::chars_format::general, 9);
      out.write(buffer, result.ptr - buffer);
    }
    out << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error("error writing plot data file '" + file.string() + "'");
}

}  // namespace pf::plot
