// The one error type for a refused launch file: everything needed for a one-line message.
#pragma once

#include <stdexcept>
#include <string>

namespace pf::launch {

class LaunchFileError : public std::runtime_error {
 public:
  LaunchFileError(const std::string& file, int line, const std::string& key_path, const std::string& reason)
      : std::runtime_error(format(file, line, key_path, reason)) {}

 private:
  static std::string format(const std::string& file, int line, const std::string& key_path,
                            const std::string& reason) {
    std::string out = file;
    if (line > 0) out += ":" + std::to_string(line);
    out += ": ";
    if (!key_path.empty()) out += key_path + ": ";
    out += reason;
    return out;
  }
};

}  // namespace pf::launch
