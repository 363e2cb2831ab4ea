#include "core/args.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace svr {

TEST(Args, PositionalsOptionsAndFlags) {
    const char* argv[] = {"tool", "in.nrrd", "--size", "4x5x6", "--quiet", "--k=v", "out"};
    Args args(7, argv, {"quiet"});
    ASSERT_EQ(args.positionals().size(), 2u);
    EXPECT_EQ(args.positionals()[0], "in.nrrd");
    EXPECT_EQ(args.positionals()[1], "out");
    EXPECT_TRUE(args.flag("quiet"));
    EXPECT_EQ(args.str("k", ""), "v");
    EXPECT_EQ(parseIntList(args.required("size"), 3, "--size"), (std::vector<std::int64_t>{4, 5, 6}));
}

TEST(Args, OneLetterOptions) {
    const char* argv[] = {"tool", "in", "-o", "out.png", "-5x"};
    Args args(5, argv);
    EXPECT_EQ(args.str("o", ""), "out.png");
    ASSERT_EQ(args.positionals().size(), 2u); // "-5x" is not an option
}

TEST(Args, BadValuesAreClearErrors) {
    const char* argv[] = {"tool", "--n", "12abc", "--missing"};
    EXPECT_THROW(Args(4, argv), Error); // --missing needs a value
    Args args(3, argv);
    EXPECT_THROW(args.integer("n", 0), Error);
    EXPECT_THROW(parseNumber("nan", "x"), Error);
    EXPECT_THROW(parseNumber("1e999", "x"), Error);
    EXPECT_THROW(parseIntList("1x2", 3, "--size"), Error);
    EXPECT_THROW(args.allowOnly({"other"}), Error);
}

} // namespace svr
