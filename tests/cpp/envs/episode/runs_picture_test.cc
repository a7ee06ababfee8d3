#include "envs/episode/runs_picture.h"

#include <gtest/gtest.h>

#include "common/bitmap_font.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

bool Same(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// The pixels of `color` in rows [y0, y1).
int CountColorInRows(const Image& image, Rgb color, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < image.width(); ++x) n += Same(image.At(x, y), color);
  }
  return n;
}

class RunsPictureTest : public ::testing::Test {
 protected:
  RunsPictureTest() : world_(WorldSet::Parse("gen:0:1", std::nullopt).Load(0)) {}
  RunPicture Run(bool success, bool collision) const {
    RunPicture run;
    run.path = {{world_.start.x, world_.start.y}, {world_.start.x, world_.start.y + 3}};
    run.success = success;
    run.time = success ? 12.5 : 0;
    if (collision) run.collision = Point2{world_.start.x, world_.start.y + 3};
    return run;
  }
  World world_;
};

// The map on top, unchanged in size; below it a caption whose lines carry the world, the
// totals, one line per run with its path's colour as the swatch, and the map's legend.
TEST_F(RunsPictureTest, TheCaptionExplainsTheMapAndTheRuns) {
  const WorldView view;
  const Image map = RenderWorld(world_, view);
  const Image picture = RenderRuns(world_, {Run(true, false), Run(false, true), Run(false, false)});
  EXPECT_EQ(picture.width(), map.width());
  const int caption_lines = 2 + 3 + 2;
  EXPECT_EQ(picture.height(), map.height() + 12 + caption_lines * 11);
  // Every run's path colour is a swatch in its own caption line (run r on line 2 + r).
  for (int r = 0; r < 3; ++r) {
    const int y0 = map.height() + 6 + (2 + r) * 11;
    EXPECT_GT(CountColorInRows(picture, RunColor(r), y0, y0 + 11), 20) << "run " << r;
  }
  // The legend's swatches carry the map's colours, below the run lines.
  const int legend = map.height() + 6 + 5 * 11;
  for (const Rgb color : {kReferencePathColor, kStartColor, kGoalColor, kObstacleColor})
    EXPECT_GT(CountColorInRows(picture, color, legend, picture.height()), 10);
  // The title line holds text (the world's name).
  EXPECT_GT(CountColorInRows(picture, {30, 30, 30}, map.height() + 6, map.height() + 17),
            TextWidth(world_.id) / 2);
  // The collision is marked on the map.
  EXPECT_GT(CountColorInRows(picture, {230, 20, 20}, 0, map.height()), 20);
}

TEST_F(RunsPictureTest, ManyRunsAreListedUpToTheCapThenSummed) {
  const std::vector<RunPicture> runs(kCaptionRunLines + 5, Run(true, false));
  const Image picture = RenderRuns(world_, runs);
  const Image map = RenderWorld(world_, {});
  // title, totals on two lines ("15 runs: 15 success, 0 collision, 0 timeout" is wider than
  // the map), the listed runs, the sum of the others, the legend
  EXPECT_EQ(picture.height(), map.height() + 12 + (1 + 2 + kCaptionRunLines + 1 + 2) * 11);
}

// Ten runs' totals ("10 runs: 8 success, 0 collision, 2 timeout") are wider than BARN's
// 260 px map: they wrap onto a second line instead of running off the picture's edge.
TEST_F(RunsPictureTest, TotalsWiderThanTheMapWrapOntoAnotherLine) {
  std::vector<RunPicture> runs(8, Run(true, false));
  runs.push_back(Run(false, false));
  runs.push_back(Run(false, false));
  const Image map = RenderWorld(world_, {});
  ASSERT_GT(TextWidth("10 runs: 8 success, 0 collision, 2 timeout"), map.width() - 12);
  const Image picture = RenderRuns(world_, runs);
  EXPECT_EQ(picture.height(), map.height() + 12 + (1 + 2 + 10 + 2) * 11);
  // No text touches the right edge: the last 6 px columns of the caption stay background.
  int dark = 0;
  for (int y = map.height(); y < picture.height(); ++y) {
    for (int x = picture.width() - 6; x < picture.width(); ++x)
      dark += Same(picture.At(x, y), {30, 30, 30});
  }
  EXPECT_EQ(dark, 0);
}

}  // namespace
}  // namespace barn
