#include "config/data_path.hpp"

#include <cstdlib>

#include "config/yaml_config.hpp"

namespace pf::config {

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("PF_DATA_DIR"); env && *env) return env;
  return PF_SOURCE_DATA_DIR;
}

std::filesystem::path resolve_named_file(const std::string& name_or_path, const std::string& subdir) {
  const std::filesystem::path direct(name_or_path);
  if (std::filesystem::is_regular_file(direct)) return direct;
  const std::filesystem::path named = data_dir() / subdir / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && std::filesystem::is_regular_file(named)) return named;
  throw ConfigError(name_or_path + ": no such file, and no shipped file " + named.string());
}

}  // namespace pf::config
