#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "plot/flight_plots.hpp"
#include "synthetic_flight.hpp"

namespace pf::plot {
namespace {

using test::ScratchDir;

// The message of the runtime_error write_flight_plots throws; fails the test if none is.
std::string plot_error(const std::filesystem::path& csv, const std::filesystem::path& out) {
  try {
    write_flight_plots(csv, out, PlotOptions{});
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  ADD_FAILURE() << "write_flight_plots did not throw for " << csv;
  return {};
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

std::string header_line() {
  std::string header;
  for (const auto& name : test::standard_columns()) header += (header.empty() ? "" : ",") + name;
  return header;
}

// One valid row, all needed columns in standard order (identity attitudes).
std::string valid_row(double t) {
  std::string row = std::to_string(t);
  for (const auto& name : test::standard_columns()) {
    if (name == "t") continue;
    row += (name == "qw" || name == "qdw") ? ",1" : ",0";
  }
  return row;
}

TEST(FlightCsvErrors, MissingColumnIsNamed) {
  ScratchDir dir;
  auto columns = test::standard_columns();
  columns.erase(std::find(columns.begin(), columns.end(), "pz"));
  test::SyntheticFlight flight;
  flight.columns = columns;
  write_synthetic_flight(dir.path() / "flight.csv", flight);

  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("'pz'"), std::string::npos) << message;
  EXPECT_NE(message.find("flight.csv"), std::string::npos) << message;
  // Input is validated before anything is written.
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

TEST(FlightCsvErrors, NonexistentFileIsNamed) {
  ScratchDir dir;
  const auto missing = dir.path() / "no_such_flight.csv";
  const std::string message = plot_error(missing, dir.path() / "out");
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
}

TEST(FlightCsvErrors, BadNumberNamesLineAndColumn) {
  ScratchDir dir;
  std::string bad = valid_row(0.01);
  // Field index of qx in the standard order is 11 (0-based): replace it with text.
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = bad.find(',', start)) != std::string::npos; start = comma + 1) {
    fields.push_back(bad.substr(start, comma - start));
  }
  fields.push_back(bad.substr(start));
  fields[11] = "oops";
  bad.clear();
  for (const auto& field : fields) bad += (bad.empty() ? "" : ",") + field;
  write_text(dir.path() / "flight.csv", header_line() + "\n" + valid_row(0.0) + "\n" + bad + "\n");

  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  EXPECT_NE(message.find("'qx'"), std::string::npos) << message;
  EXPECT_NE(message.find("oops"), std::string::npos) << message;
}

TEST(FlightCsvErrors, ShortRowNamesLine) {
  ScratchDir dir;
  write_text(dir.path() / "flight.csv", header_line() + "\n" + valid_row(0.0) + "\n1,2,3\n");
  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
}

TEST(FlightCsvErrors, HeaderWithoutRowsIsRejected) {
  ScratchDir dir;
  write_text(dir.path() / "flight.csv", header_line() + "\n");
  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("no data rows"), std::string::npos) << message;
}

TEST(FlightCsvErrors, EmptyFileIsRejected) {
  ScratchDir dir;
  write_text(dir.path() / "flight.csv", "");
  const std::string message = plot_error(dir.path() / "flight.csv", dir.path() / "out");
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

}  // namespace
}  // namespace pf::plot
