#include "logger/csv_format.hpp"

#include <charconv>

namespace pf::logger {

std::string csv_file_name(std::string_view topic) {
  std::string name(topic);
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return name + ".csv";
}

void append_csv_double(std::string& out, double value) {
  // %.17g is the contract (tools parse it with strtod); 17 significant digits always
  // round-trip a binary64, and it spells non-finite values nan/inf. to_chars with a precision
  // is specified as printf's %.*g, and it does not take glibc's multi-precision path, which was
  // a sixth of the recorder's CPU.
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  out.append(buffer, result.ptr);
}

void append_csv_unsigned(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_csv_signed(std::string& out, std::int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_csv_string(std::string& out, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += text;
    return;
  }
  out += '"';
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace pf::logger
