#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pf::plot::test {

// A scratch directory removed when the test ends, named after the running test so parallel
// ctest runs never share one.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

struct SyntheticFlight {
  std::size_t rows = 400;
  double duration_s = 25.0;
  std::vector<std::string> columns;  // empty: every needed column in the usual order
  bool measurement_noise = true;     // measured position differs from the true one
};

// The usual column order of a flight CSV.
std::vector<std::string> standard_columns();

// Writes a deterministic flight along the paper's 1 m square: the true position follows the
// set-point with a first-order lag, attitude and controls vary smoothly. A column named in
// `columns` but unknown here is written as the text "cruise", to prove extras are not parsed.
void write_synthetic_flight(const std::filesystem::path& csv, const SyntheticFlight& flight);

// Data lines (not comments) of a whitespace-separated file, split into numbers.
std::vector<std::vector<double>> read_data_rows(const std::filesystem::path& file);

bool starts_with_png_signature(const std::filesystem::path& file);

}  // namespace pf::plot::test
