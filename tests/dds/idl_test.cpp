#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#ifndef PF_IDL_FILE
#error "pf_idl must publish PF_IDL_FILE"
#endif

// The MCAP recorder embeds this text as the schema, so the path must name the real contract.
TEST(Idl, SourcePathIsExposedToCxx) {
    std::ifstream in(PF_IDL_FILE);
    ASSERT_TRUE(in) << PF_IDL_FILE;
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("struct NodeHealth"), std::string::npos);
}
