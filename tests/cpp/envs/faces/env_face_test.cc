#include "envs/faces/env_face.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace barn {
namespace {

// The action contract the README states: outside [-1, 1] clipped per component, a wrong
// size or a non-finite component refused with its index.
TEST(EnvFaceTest, ActionsAreClippedPerComponentAndNonFiniteOnesRefused) {
  EXPECT_EQ(CheckedAction({5.0f, -7.0f, 0.25f, -1.0f}, 4),
            (std::vector<float>{1.0f, -1.0f, 0.25f, -1.0f}));
  try {
    CheckedAction({0.0f, NAN}, 2);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("action[1] is not finite"), std::string::npos);
  }
  try {
    CheckedAction({0.0f}, 2);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("action must have 2 values, got 1"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace barn
