#include "envs/episode/episode_render.h"

#include <gtest/gtest.h>

#include "worlds/world_set.h"

namespace barn {
namespace {

// One second into an episode on the first generated world.
class EpisodeRenderTest : public ::testing::Test {
 protected:
  EpisodeRenderTest()
      : world_(WorldSet::Parse("gen:0:1", std::nullopt).Load(0)),
        episode_(world_, DefaultNavigationConfig(), 3) {}
  World world_;
  NavigationEpisode episode_;
};

int CountColor(const Image& image, Rgb color) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const Rgb p = image.At(x, y);
      n += p.r == color.r && p.g == color.g && p.b == color.b;
    }
  }
  return n;
}

TEST_F(EpisodeRenderTest, FrameShowsRobotLaserPlanAndBand) {
  episode_.Advance(1.0);
  const NavigationEpisode& episode = episode_;
  EpisodeRenderer renderer;
  const Image frame = renderer.Render(episode);
  const WorldView& view = renderer.view();
  EXPECT_EQ(frame.width(), 260);  // 6.5 m x 15 m at 40 px/m
  EXPECT_EQ(frame.height(), 600);
  // The robot's centre is drawn in the chassis colour.
  const Pose2 pose = episode.robot_pose();
  const Rgb centre = frame.At(static_cast<int>(view.PixelX(pose.x - 0.1 * std::cos(pose.yaw))),
                              static_cast<int>(view.PixelY(pose.y - 0.1 * std::sin(pose.yaw))));
  EXPECT_EQ(centre.r, 30);
  EXPECT_EQ(centre.g, 30);
  EXPECT_GT(CountColor(frame, {230, 30, 30}), 50);   // laser hits on obstacles
  EXPECT_GT(CountColor(frame, {220, 40, 160}), 20);  // the TEB band
  EXPECT_GT(CountColor(frame, {40, 160, 40}), 20);   // global plan (and start marker)
  // RgbBytes is the (height, width, 3) layout, row by row.
  const std::string bytes = frame.RgbBytes();
  ASSERT_EQ(bytes.size(), 260u * 600u * 3u);
  const Rgb p = frame.At(17, 311);
  EXPECT_EQ(static_cast<uint8_t>(bytes[(311 * 260 + 17) * 3 + 1]), p.g);
}

TEST_F(EpisodeRenderTest, FramesFollowTheEpisode) {
  episode_.Step();
  EpisodeRenderer renderer;
  const std::string first = renderer.Render(episode_).RgbBytes();
  episode_.Advance(2.0);
  const std::string later = renderer.Render(episode_).RgbBytes();
  EXPECT_NE(first, later);
  // Rendering twice without stepping gives the same frame (the cached background is reused).
  EXPECT_EQ(renderer.Render(episode_).RgbBytes(), later);
}

}  // namespace
}  // namespace barn
