#include "test_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <vector>

namespace pf::test {
namespace {

// Each suite run left some 400 MB of passed tests' flights in /tmp (the paper square alone 150 MB).
class ScratchDirectories : public ::testing::EmptyTestEventListener {
 public:
  // gtest owns the listener once appended, and outlives every test that adds to it.
  static ScratchDirectories& instance() {
    static ScratchDirectories* const listener = [] {
      auto* l = new ScratchDirectories;
      ::testing::UnitTest::GetInstance()->listeners().Append(l);
      return l;
    }();
    return *listener;
  }
  void add(const std::filesystem::path& dir) {
    std::lock_guard lock(mutex_);
    dirs_.push_back(dir);
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    const char* keep = std::getenv("PF_TEST_KEEP");
    if (!unit.Passed() || (keep != nullptr && std::string(keep) == "1")) return;
    std::lock_guard lock(mutex_);
    for (const auto& dir : dirs_) {
      std::error_code ignored;  // a directory a test removed itself is fine
      std::filesystem::remove_all(dir, ignored);
    }
  }

 private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> dirs_;
};

}  // namespace

std::string bin(const std::string& name) { return std::string(PF_BIN_DIR) + "/" + name; }
std::string source_root() { return PF_SOURCE_DIR; }
std::string source(const std::string& path) { return source_root() + "/" + path; }

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pf-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ScratchDirectories::instance().add(dir);
  return dir;
}

void remove_when_passed(const std::filesystem::path& path) { ScratchDirectories::instance().add(path); }

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace pf::test
