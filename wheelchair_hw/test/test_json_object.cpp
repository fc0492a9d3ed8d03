#include <gtest/gtest.h>

#include <cmath>

#include "wheelchair_hw/json_object.h"

using wheelchair_hw::JsonObject;

TEST(JsonObject, KeepsOrderQuotesAndNullsNonFinite) {
  JsonObject o;
  o.add("sim_s", 71.28, "%.2f").add("n", 3).add("ok", true).add("name", "a \"b\"\n");
  o.add("bad", NAN).add("list", std::vector<double>{1.5, INFINITY}).addRaw("sub", JsonObject().add("x", 1).str());
  EXPECT_EQ(o.str(),
            "{\"sim_s\": 71.28, \"n\": 3, \"ok\": true, \"name\": \"a \\\"b\\\"\\u000a\", \"bad\": null, "
            "\"list\": [1.5, null], \"sub\": {\"x\": 1}}");
  EXPECT_EQ(JsonObject().str(), "{}");
}
