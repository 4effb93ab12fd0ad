// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "allanite/error.hpp"
#include "allanite/series.hpp"

using namespace allanite;

TEST(Series, DataKindNamesRoundTrip) {
  for (DataKind k : {DataKind::Rate, DataKind::Increment, DataKind::Phase})
    EXPECT_EQ(parseDataKind(dataKindName(k)), k);
  EXPECT_FALSE(parseDataKind("frequency").has_value());
}

TEST(Series, RunFindsAxisByName) {
  allanite::Run run;
  run.axes.push_back(Axis{"x", "m/s^2", 0.01, DataKind::Rate, {1.0, 2.0}});
  ASSERT_NE(run.axis("x"), nullptr);
  EXPECT_EQ(run.axis("x")->size(), 2);
  EXPECT_DOUBLE_EQ(run.axis("x")->duration(), 0.02);
  EXPECT_EQ(run.axis("y"), nullptr);
}

TEST(Error, FormatsLocation) {
  Error e{ErrorCode::Number, "not a number", "a b.csv", 12, 3};
  EXPECT_EQ(e.toString(), "a b.csv:12:3: not a number");
  e.column = 0;
  EXPECT_EQ(e.toString(), "a b.csv:12: not a number");
  Result<int> r = e;
  EXPECT_FALSE(r.ok());
  Result<int> v = 4;
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, 4);
}
