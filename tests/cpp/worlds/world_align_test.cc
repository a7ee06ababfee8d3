// The cylinders of every BARN world file equal those rebuilt from its grid by the grid
// rule plus the containment walls (so generated worlds are built exactly like BARN's).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/cpp/test_data.h"
#include "worlds/barn_dataset.h"
#include "worlds/world.h"

namespace barn {
namespace {

// Cylinder centres on the 0.075 m lattice, as integer keys, sorted.
std::vector<std::pair<long, long>> Keys(const std::vector<Cylinder>& cylinders) {
  std::vector<std::pair<long, long>> keys;
  for (const Cylinder& c : cylinders) {
    keys.emplace_back(std::lround(c.center.x / 0.075), std::lround(c.center.y / 0.075));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

TEST(WorldAlignTest, WorldFileCylindersEqualThoseRebuiltFromTheGrid) {
  BARN_REQUIRE_DATASET(data);
  const BarnDataset dataset(data);
  size_t fewest = 1000, most = 0;
  for (int i = 0; i < 300; ++i) {
    const World loaded = dataset.Load(i);
    ASSERT_TRUE(loaded.grid.has_value());
    const World rebuilt = MakeBarnWorld("rebuilt", *loaded.grid, loaded.path.cells);
    ASSERT_EQ(loaded.cylinders.size(), rebuilt.cylinders.size()) << "world " << i;
    EXPECT_EQ(Keys(loaded.cylinders), Keys(rebuilt.cylinders)) << "world " << i;
    double worst = 0;
    for (const Cylinder& c : loaded.cylinders) {
      worst = std::max(worst, std::abs(c.center.x / 0.075 - std::lround(c.center.x / 0.075)));
      EXPECT_DOUBLE_EQ(c.radius, 0.075);
    }
    EXPECT_LT(worst * 0.075, 1e-6) << "world " << i << " has off-lattice cylinders";
    fewest = std::min(fewest, loaded.cylinders.size());
    most = std::max(most, loaded.cylinders.size());
  }
  EXPECT_EQ(fewest, 181u);
  EXPECT_EQ(most, 365u);
}

}  // namespace
}  // namespace barn
