#include "flight_table.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace pf::plot {
namespace {

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      return fields;
    }
    fields.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool parse_double(std::string_view text, double& value) {
  // from_chars rejects a leading '+', which some CSV writers emit.
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

}  // namespace

const std::vector<double>& FlightTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return columns[i];
  }
  throw std::logic_error("flight table has no column '" + std::string(name) + "'");
}

FlightTable read_flight_csv(const std::filesystem::path& csv,
                            const std::vector<std::string>& wanted_columns) {
  std::ifstream in(csv);
  if (!in) {
    throw std::runtime_error("cannot open flight CSV " + quoted(csv) + ": " +
                             std::strerror(errno));
  }

  std::string line;
  std::size_t line_number = 0;
  bool have_header = false;
  while (!have_header && std::getline(in, line)) {
    ++line_number;
    have_header = !trim(line).empty();
  }
  if (!have_header) {
    throw std::runtime_error("flight CSV " + quoted(csv) + " is empty (no header line)");
  }
  // A UTF-8 byte-order mark (spreadsheet exports) would otherwise glue onto the first name.
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);

  const std::vector<std::string_view> header = split_fields(line);
  std::vector<std::size_t> field_index_of_wanted;
  std::size_t fields_needed = 0;
  for (const std::string& name : wanted_columns) {
    std::size_t found = header.size();
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) {
        found = i;
        break;
      }
    }
    if (found == header.size()) {
      throw std::runtime_error("flight CSV " + quoted(csv) + " lacks column '" + name +
                               "' (header line " + std::to_string(line_number) + ")");
    }
    field_index_of_wanted.push_back(found);
    fields_needed = std::max(fields_needed, found + 1);
  }

  FlightTable table;
  table.names = wanted_columns;
  table.columns.resize(wanted_columns.size());

  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) continue;
    const std::vector<std::string_view> fields = split_fields(line);
    if (fields.size() < fields_needed) {
      throw std::runtime_error("flight CSV " + quoted(csv) + " line " +
                               std::to_string(line_number) + ": " +
                               std::to_string(fields.size()) + " fields, header has " +
                               std::to_string(header.size()));
    }
    for (std::size_t w = 0; w < wanted_columns.size(); ++w) {
      const std::string_view text = fields[field_index_of_wanted[w]];
      double value = 0.0;
      if (!parse_double(text, value)) {
        constexpr std::size_t kShownChars = 40;
        throw std::runtime_error("flight CSV " + quoted(csv) + " line " +
                                 std::to_string(line_number) + ", column '" +
                                 wanted_columns[w] + "': '" +
                                 std::string(text.substr(0, kShownChars)) +
                                 "' is not a number");
      }
      table.columns[w].push_back(value);
    }
  }
  if (in.bad()) {
    throw std::runtime_error("error reading flight CSV " + quoted(csv) + " after line " +
                             std::to_string(line_number));
  }
  if (table.row_count() == 0) {
    throw std::runtime_error("flight CSV " + quoted(csv) + " has a header but no data rows");
  }
  return table;
}

}  // namespace pf::plot
