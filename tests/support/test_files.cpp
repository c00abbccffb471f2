#include "test_files.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace pf::test {

std::string bin(const std::string& name) { return std::string(PF_BIN_DIR) + "/" + name; }
std::string source_root() { return PF_SOURCE_DIR; }
std::string source(const std::string& path) { return source_root() + "/" + path; }

std::filesystem::path fresh_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("pf-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace pf::test
