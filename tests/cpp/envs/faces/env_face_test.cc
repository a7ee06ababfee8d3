#include "envs/faces/env_face.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/episode/episode_render.h"
#include "envs/faces/tuning_face.h"

namespace barn {
namespace {

// The action contract docs/client.md states: outside [-1, 1] clipped per component, a wrong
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

TEST(EnvFaceTest, InfoIsCheckedAgainstTheSpecByKeyDtypeAndSize) {
  const auto entry = [](std::string key, DType dtype, std::vector<int64_t> shape) {
    ArraySpec spec;
    spec.key = std::move(key);
    spec.dtype = dtype;
    spec.shape = std::move(shape);
    return spec;
  };
  FaceSpec spec;
  spec.name = "test";
  spec.info = {entry("info:success", DType::kBool, {}), entry("info:time", DType::kFloat64, {}),
               entry("info:params", DType::kFloat64, {2}), entry("info:world", DType::kString, {})};
  const Info good = {{"success", true},
                     {"time", 3.5},
                     {"params", std::vector<double>{1, 2}},
                     {"world", std::string("barn:0")}};
  EXPECT_NO_THROW(CheckInfoAgainstSpec(spec, good));
  const auto refused = [&](Info info, const std::string& needle) {
    try {
      CheckInfoAgainstSpec(spec, info);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const std::logic_error& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  Info swapped = good;
  std::swap(swapped[0], swapped[1]);
  refused(swapped, "info entry 0 is 'time', its spec says 'info:success'");
  Info short_list = good;
  short_list[2].second = std::vector<double>{1};
  refused(short_list, "('params') does not hold a float64 of size 2");
  Info wrong_type = good;
  wrong_type[3].second = 1.0;
  refused(wrong_type, "('world') does not hold a");
  refused(Info(good.begin(), good.begin() + 3), "gives 3 info entries, its spec lists 4");
}

// A face renders its own episode: refused before the first reset, then the episode renderer's
// frame of it, again after the episode moves on.
TEST(EnvFaceTest, RendersItsEpisodeOnceReset) {
  TuningFace face({{"world_set", std::string("gen:2:3")}});
  EXPECT_THROW(face.Render(), std::invalid_argument);
  Observation obs;
  Info info;
  face.Reset(4, {}, &obs, &info);
  EpisodeRenderer reference;
  EXPECT_EQ(face.Render().RgbBytes(), reference.Render(*face.episode()).RgbBytes());
  face.Step({0.0f, 0.0f, 0.0f, 0.0f}, &obs, &info);
  const Image moved = face.Render();
  EXPECT_EQ(moved.width(), reference.view().width_px());
  EXPECT_EQ(moved.RgbBytes(), reference.Render(*face.episode()).RgbBytes());
}

}  // namespace
}  // namespace barn
