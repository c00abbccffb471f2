#include "substitution.hpp"

#include "launch_error.hpp"

namespace pf::launch {
namespace {

bool valid_var_name(const std::string& name) {
  if (name.empty()) return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!(letter || (digit && i > 0)) && c != '-' && c != '.') return false;
  }
  return true;
}

}  // namespace

std::string expand_vars(const SourcedString& value, const std::map<std::string, std::string>& vars,
                        const std::string& file) {
  const std::string& text = value.text;
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 3, "$${") == 0) {
      out += "${";
      i += 3;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string::npos)
      throw LaunchFileError(
          file, value.line, value.key_path,
          "unterminated '${' at offset " + std::to_string(i) + " (write '$${' for a literal '${')");
    const std::string name = text.substr(i + 2, close - i - 2);
    if (!valid_var_name(name))
      throw LaunchFileError(file, value.line, value.key_path,
                            "invalid variable name '${" + name + "}' at offset " + std::to_string(i));
    const auto found = vars.find(name);
    if (found == vars.end())
      throw LaunchFileError(
          file, value.line, value.key_path,
          "unknown variable '${" + name + "}' (define it under 'vars:' or pass --var " + name + "=VALUE)");
    out += found->second;
    i = close + 1;
  }
  return out;
}

}  // namespace pf::launch
