#include "planner/strings.h"

#include <gtest/gtest.h>

namespace graspcheck {
namespace {

using List = std::vector<std::string>;

TEST(SplitList, ItemsBetweenSeparatorsWithoutEmptyOnes) {
  EXPECT_EQ(SplitList("close,gravity6,shake"), (List{"close", "gravity6", "shake"}));
  EXPECT_EQ(SplitList(",a,,b,"), (List{"a", "b"}));
  EXPECT_EQ(SplitList("one"), (List{"one"}));
  EXPECT_TRUE(SplitList("").empty());
  EXPECT_TRUE(SplitList(",,").empty());
  EXPECT_EQ(SplitList("x y;z", ';'), (List{"x y", "z"}));
}

}  // namespace
}  // namespace graspcheck
