#include "uraftFrameRate.h"

#include <gtest/gtest.h>

namespace
{

TEST(FrameRate, IsTheInverseOfTheMedianInterval)
{
  // One late frame does not move the median of the intervals 0.1, 0.1, 0.5, 0.1.
  EXPECT_NEAR(uraft::FrameRate({ 0.0, 0.1, 0.2, 0.7, 0.8 }), 10.0, 1e-9);
  // An even count averages the two middle intervals of 0.1, 0.3, 0.1, 0.3.
  EXPECT_NEAR(uraft::FrameRate({ 0.0, 0.1, 0.4, 0.5, 0.8 }), 5.0, 1e-9);
}

TEST(FrameRate, IsZeroWithoutAPositiveInterval)
{
  EXPECT_EQ(uraft::FrameRate({}), 0.0);
  EXPECT_EQ(uraft::FrameRate({ 3.0 }), 0.0);
  EXPECT_EQ(uraft::FrameRate({ 1.0, 1.0, 1.0 }), 0.0);
  EXPECT_EQ(uraft::FrameRate({ 2.0, 1.0, 0.0 }), 0.0);
}

} // namespace
