#include "mcap/omgidl_evolution.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace pf::mcap {
namespace {

using Names = std::vector<std::string>;

constexpr const char* kRecorded = R"(
module pf { module msg {
const unsigned long NAME_LENGTH = 64;
const string GREETING = "say \"hi\"; struct Ack { };";
struct Vec3 { double x; double y; double z; };
enum Mode { MODE_IDLE, MODE_FLYING };
typedef long Count, Tally[2];
@final struct Ack {
  @key unsigned long vehicle_id;   // a comment that later changed
  string<NAME_LENGTH> node;
  Vec3 where;
  Mode mode;
  Tally tally;
  unsigned long long step;
};
struct Other { double a; };
}; };
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(OmgIdlEvolution, CommentsLayoutAndOtherTypesDoNotCount) {
  std::string ours = with(kRecorded, "// a comment that later changed", "/* another\n comment */");
  ours = with(ours, "unsigned long long step;", "unsigned   long\n long step ;");
  ours = with(ours, "struct Other { double a; };", "struct Other { float a; double b; };");
  EXPECT_EQ(appended_members(kRecorded, ours, "pf::msg::Ack"), Names{});
  EXPECT_EQ(appended_members(kRecorded, ours, "Ack"), Names{});
  EXPECT_EQ(appended_members(kRecorded, kRecorded, "pf::msg::Vec3"), Names{});
  // A struct inside a string constant is text, not a definition.
  EXPECT_EQ(appended_members(kRecorded,
                             with(kRecorded, "hi\\\"; struct Ack { };", "hi\\\"; struct Ack { long x; };"),
                             "pf::msg::Ack"),
            Names{});
  EXPECT_EQ(appended_members(kRecorded, ours, "pf::msg::Other"), std::nullopt);
}

TEST(OmgIdlEvolution, MembersAddedAtTheEndAreNamedInOrder) {
  const std::string ours = with(kRecorded, "unsigned long long step;",
                                "unsigned long long step; unsigned long frames; sequence<Vec3, 4> seen[2];");
  EXPECT_EQ(appended_members(kRecorded, ours, "pf::msg::Ack"), (Names{"frames", "seen"}));
}

TEST(OmgIdlEvolution, AnyOtherChangeOfTheStructOrOfWhatItUsesIsNotAnAppend) {
  const auto changed = [](const std::string& from, const std::string& to) {
    return appended_members(kRecorded, with(kRecorded, from, to), "pf::msg::Ack");
  };
  EXPECT_EQ(changed("unsigned long long step;", "long long step;"), std::nullopt) << "a type changed";
  EXPECT_EQ(changed("Vec3 where;", "Vec3 where; double inserted;"), std::nullopt) << "inserted in the middle";
  EXPECT_EQ(changed("  Vec3 where;\n", ""), std::nullopt) << "removed";
  EXPECT_EQ(changed("unsigned long long step;", "unsigned long long stamp;"), std::nullopt) << "renamed";
  EXPECT_EQ(changed("double z; };", "double z; double w; };"), std::nullopt) << "a struct it uses grew";
  EXPECT_EQ(changed("NAME_LENGTH = 64", "NAME_LENGTH = 32"), std::nullopt) << "a bound it uses changed";
  EXPECT_EQ(changed("@final struct Ack {", "@final struct Ack : Other {"), std::nullopt) << "a base struct";
  EXPECT_EQ(changed("@final struct Ack", "@appendable struct Ack"), std::nullopt) << "its extensibility";
  EXPECT_EQ(changed("MODE_IDLE, MODE_FLYING", "MODE_FLYING, MODE_IDLE"), std::nullopt) << "an enum it uses";
  EXPECT_EQ(changed("typedef long Count, Tally[2];", "typedef long Count, Tally[3];"), std::nullopt)
      << "the second name of a typedef";
  EXPECT_EQ(changed("Vec3 where;", "Vec3 where; Included elsewhere;"), std::nullopt)
      << "a type neither text defines (from an #include) cannot be vouched for";
  EXPECT_EQ(changed("  Mode mode;\n", "  Included mode;\n"), std::nullopt);
  EXPECT_EQ(appended_members(with(kRecorded, "step;", "step; double more;"), kRecorded, "pf::msg::Ack"),
            std::nullopt)
      << "this build lacks a recorded member";
}

TEST(OmgIdlEvolution, ATypeMissingFromEitherTextIsNotAnAppend) {
  EXPECT_EQ(appended_members(kRecorded, kRecorded, "pf::msg::Missing"), std::nullopt);
  EXPECT_EQ(appended_members("", kRecorded, "pf::msg::Ack"), std::nullopt);
  EXPECT_EQ(appended_members(kRecorded, kRecorded, "pf::msg::NAME_LENGTH"), std::nullopt) << "not a struct";
}

TEST(OmgIdlEvolution, DefinesStructTellsWhetherASchemaSaysAnythingOfTheType) {
  EXPECT_TRUE(defines_struct(kRecorded, "pf::msg::Ack"));
  EXPECT_TRUE(defines_struct(kRecorded, "Vec3"));
  EXPECT_FALSE(defines_struct(kRecorded, "pf::msg::NAME_LENGTH"));
  EXPECT_FALSE(defines_struct(kRecorded, "pf::msg::Mode"));
  EXPECT_FALSE(defines_struct(kRecorded, "pf::msg::Missing"));
  EXPECT_FALSE(defines_struct("", "pf::msg::Ack"));
}

// The change this exists for: LockstepAck before 14266f9 had neither promise member.
TEST(OmgIdlEvolution, TheLockstepAckBeforeItsPromiseIsAnAppend) {
  std::ifstream in(PF_IDL_FILE);
  std::stringstream text;
  text << in.rdbuf();
  const std::string ours = text.str();
  ASSERT_FALSE(ours.empty()) << PF_IDL_FILE;
  std::string before = with(ours, "unsigned long promised_frames;", "");
  before = with(before, "unsigned long long frame_period_ns;", "");
  EXPECT_EQ(appended_members(before, ours, "pf::msg::LockstepAck"),
            (Names{"promised_frames", "frame_period_ns"}));
  for (const char* type : {"pf::msg::ImuState", "pf::msg::LockstepClock", "pf::msg::ControllerStatus"})
    EXPECT_EQ(appended_members(before, ours, type), Names{}) << type;
}

}  // namespace
}  // namespace pf::mcap
