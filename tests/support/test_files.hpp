#pragma once
// Where the multi-process tests find the project's programs and sources, and the scratch files
// they work in. Shared by every test directory that starts real processes.
#include <filesystem>
#include <string>

namespace pf::test {

std::string bin(const std::string& name);     // build/bin/NAME
std::string source_root();                    // the repository (pf-launch --root)
std::string source(const std::string& path);  // a repository path
// An empty directory for one test, named after it and this test process (so parallel ctest
// runs never share one). It is removed when the test program ends with every test passed, and
// kept for a look when one failed (or with PF_TEST_KEEP=1 in the environment).
std::filesystem::path fresh_dir(const std::string& name);
// The same fate for a scratch path made outside a fresh_dir (e.g. a log written beside one).
void remove_when_passed(const std::filesystem::path& path);
std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& text);

}  // namespace pf::test
