#pragma once
// Just enough of an RFC 4180 reader for the logger's CSV files (quoted fields may hold commas).
#include <filesystem>
#include <string>
#include <vector>

namespace pf::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// Throws std::runtime_error naming the file on a file that cannot be read.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace pf::test
