// Direct tests of ${var} expansion, whose edge cases are awkward to reach through the binary.
#include "substitution.hpp"

#include <gtest/gtest.h>

#include "launch_error.hpp"

namespace pf::launch {
namespace {

SourcedString at(const std::string& text) { return SourcedString{text, "processes[0].args[2]", 7}; }

TEST(ExpandVars, ReplacesEveryReference) {
  const std::map<std::string, std::string> vars{{"a", "1"}, {"b_2", "two"}};
  EXPECT_EQ(expand_vars(at("${a}-${b_2}-${a}"), vars, "f.yaml"), "1-two-1");
}

TEST(ExpandVars, LeavesShellDollarsAlone) {
  EXPECT_EQ(expand_vars(at("echo $$ $1 $HOME $(pwd) $"), {}, "f.yaml"), "echo $$ $1 $HOME $(pwd) $");
}

TEST(ExpandVars, DoubleDollarBraceIsLiteral) {
  EXPECT_EQ(expand_vars(at("$${HOME}"), {{"HOME", "no"}}, "f.yaml"), "${HOME}");
}

TEST(ExpandVars, UnknownVariableNamesFileLineAndKeyPath) {
  try {
    expand_vars(at("x ${missing}"), {}, "f.yaml");
    FAIL() << "expected LaunchFileError";
  } catch (const LaunchFileError& error) {
    EXPECT_STREQ(error.what(),
                 "f.yaml:7: processes[0].args[2]: unknown variable '${missing}' (define it under 'vars:' or pass "
                 "--var missing=VALUE)");
  }
}

TEST(ExpandVars, RejectsEmptyAndUnterminatedReferences) {
  EXPECT_THROW(expand_vars(at("${}"), {}, "f.yaml"), LaunchFileError);
  EXPECT_THROW(expand_vars(at("${a"), {{"a", "1"}}, "f.yaml"), LaunchFileError);
  EXPECT_THROW(expand_vars(at("${a b}"), {}, "f.yaml"), LaunchFileError);
}

}  // namespace
}  // namespace pf::launch
