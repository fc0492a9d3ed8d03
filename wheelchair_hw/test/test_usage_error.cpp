#include <gtest/gtest.h>

#include <string>

#include "wheelchair_hw/usage_error.h"

using wheelchair_hw::UsageError;

TEST(UsageError, OnOffAcceptsOnlyOnAndOffAndNamesTheFlag) {
  EXPECT_TRUE(UsageError::onOff("--lattice-reverse", "on"));
  EXPECT_FALSE(UsageError::onOff("--lattice-reverse", "off"));
  for (const std::string bad : {"yes", "On", "", "1"}) {
    try {
      UsageError::onOff("--lattice-reverse", bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--lattice-reverse"), std::string::npos) << e.what();
    }
  }
}

TEST(UsageError, IntegerChecksItsMinimum) {
  EXPECT_EQ(UsageError::integer("--seed", "12", 0), 12);
  EXPECT_THROW(UsageError::integer("--seed", "-1", 0), UsageError);
  EXPECT_THROW(UsageError::integer("--seed", "3x", 0), UsageError);
}
