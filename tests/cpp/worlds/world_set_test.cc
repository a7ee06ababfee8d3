#include "worlds/world_set.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "tests/cpp/test_data.h"

namespace barn {
namespace {

TEST(WorldSetTest, BarnSplitsHaveTheChallengeIndices) {
  BARN_REQUIRE_DATASET(data);
  const WorldSet test = WorldSet::Parse("barn:test", data);
  ASSERT_EQ(test.size(), 50);
  EXPECT_EQ(test.WorldId(0), "barn:0");
  EXPECT_EQ(test.WorldId(1), "barn:6");
  EXPECT_EQ(test.WorldId(49), "barn:294");
  const WorldSet train = WorldSet::Parse("barn:train", data);
  ASSERT_EQ(train.size(), 250);
  EXPECT_EQ(train.WorldId(0), "barn:1");
  EXPECT_EQ(train.WorldId(5), "barn:7");
  EXPECT_EQ(WorldSet::Parse("barn:all", data).size(), 300);
  // barn:val and barn:fit split barn:train: disjoint, together the 250, none a test world.
  const WorldSet val = WorldSet::Parse("barn:val", data), fit = WorldSet::Parse("barn:fit", data);
  ASSERT_EQ(val.size(), 50);
  ASSERT_EQ(fit.size(), 200);
  EXPECT_EQ(val.WorldId(0), "barn:1");
  EXPECT_EQ(val.WorldId(49), "barn:295");
  EXPECT_EQ(fit.WorldId(0), "barn:2");
  std::set<std::string> split;
  for (int i = 0; i < val.size(); ++i) split.insert(val.WorldId(i));
  for (int i = 0; i < fit.size(); ++i) split.insert(fit.WorldId(i));
  std::set<std::string> training;
  for (int i = 0; i < train.size(); ++i) training.insert(train.WorldId(i));
  EXPECT_EQ(split, training);
  const WorldSet listed = WorldSet::Parse("barn:3,17", data);
  ASSERT_EQ(listed.size(), 2);
  EXPECT_EQ(listed.Load(1).id, "barn:17");
}

TEST(WorldSetTest, GeneratedSetsArePrefixesOfEachOther) {
  const WorldSet small = WorldSet::Parse("gen:7:3", std::nullopt);
  const WorldSet large = WorldSet::Parse("gen:7:30", std::nullopt);
  EXPECT_EQ(small.size(), 3);
  EXPECT_EQ(small.WorldId(2), "gen:7:2");
  const World a = small.Load(2), b = large.Load(2);
  EXPECT_EQ(a.grid, b.grid);
  EXPECT_EQ(a.id, b.id);
}

TEST(WorldSetTest, DefaultIsTheEmbeddedGeneratedSet) {
  const WorldSet set = WorldSet::Parse("default", std::nullopt);
  EXPECT_EQ(set.size(), kDefaultWorldCount);
  EXPECT_EQ(set.Load(0).grid, WorldSet::Parse("gen:0:1", std::nullopt).Load(0).grid);
}

void ExpectInvalid(const std::string& name, const std::string& needle,
                   const std::optional<std::string>& data = std::nullopt) {
  try {
    WorldSet::Parse(name, data);
    FAIL() << name << " should be rejected";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(WorldSetTest, BadNamesAreRejectedWithTheReason) {
  ExpectInvalid("barn:all", "BARN_DATA_DIR");
  ExpectInvalid("barn:300", "outside 0..299");
  ExpectInvalid("barn:x", "'x'");
  ExpectInvalid("gen:1", "gen:SEED:COUNT");
  ExpectInvalid("gen:-1:5", "SEED");
  ExpectInvalid("gen:1:0", "COUNT");
  ExpectInvalid("gen:1:abc", "COUNT");
  ExpectInvalid("worlds", "unknown set");
  EXPECT_THROW(WorldSet::Parse("barn:all", std::string("/nonexistent")), std::runtime_error);
  EXPECT_THROW(WorldSet::Parse("gen:1:2", std::nullopt).Load(2), std::out_of_range);
}

TEST(WorldSetTest, DynamicSetsNameTheirLevelSeedAndLaw) {
  const WorldSet easy = WorldSet::Parse("dyna:easy:3:4", std::nullopt);
  ASSERT_EQ(easy.size(), 4);
  EXPECT_EQ(easy.WorldId(2), "dyna:easy:3:2");
  const World world = easy.Load(2);
  EXPECT_EQ(world.id, "dyna:easy:3:2");
  EXPECT_FALSE(world.moving.empty());
  EXPECT_EQ(world.moving[0].trajectory.law(), MotionLaw::kSpline);
  const WorldSet linear = WorldSet::Parse("dyna:hard:3:4:linear", std::nullopt);
  EXPECT_EQ(linear.WorldId(1), "dyna:hard:3:1:linear");
  EXPECT_EQ(linear.Load(1).moving[0].trajectory.law(), MotionLaw::kLinear);
  const WorldSet all = WorldSet::Parse("dyna:all", std::nullopt);
  ASSERT_EQ(all.size(), 60);
  EXPECT_EQ(all.WorldId(0), "dyna:easy:0:0");
  EXPECT_EQ(all.WorldId(20), "dyna:medium:0:0");
  EXPECT_EQ(all.WorldId(59), "dyna:hard:0:19");
  const WorldSet mixed = WorldSet::Parse("dyna:all:5:2:linear", std::nullopt);
  ASSERT_EQ(mixed.size(), 6);
  EXPECT_EQ(mixed.WorldId(3), "dyna:medium:5:1:linear");
  EXPECT_EQ(mixed.Load(3).id, mixed.WorldId(3));
  EXPECT_TRUE(mixed.dynamic());
  EXPECT_FALSE(WorldSet::Parse("gen:0:3", std::nullopt).dynamic());
  for (const char* bad : {"dyna:easy:0", "dyna:fast:0:3", "dyna:easy:x:3", "dyna:easy:0:0",
                          "dyna:easy:0:3:bezier", "dyna:", "dyna:all:1", "dyna:all:1:0"}) {
    try {
      WorldSet::Parse(bad, std::nullopt);
      FAIL() << bad << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(bad), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace barn
