#include "worlds/barn_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/cpp/test_data.h"
#include "worlds/sdf_world_file.h"
#include "worlds/world_generator.h"

namespace barn {
namespace {

namespace fs = std::filesystem;

// Lays out one generated world the way the challenge repository does:
// world_N.world + path_files/path_N.npy, no grids.
void WriteChallengeLayout(const fs::path& root, int index, World* written) {
  const GeneratedWorld generated = GenerateBarnWorld(5, 0);
  *written = MakeBarnWorld("gen", generated.grid, generated.path);
  fs::create_directories(root / "path_files");
  WriteSdfWorldFile((root / ("world_" + std::to_string(index) + ".world")).string(),
                    written->cylinders);
  WritePathCells((root / "path_files" / ("path_" + std::to_string(index) + ".npy")).string(),
                 written->path.cells);
}

TEST(BarnDatasetTest, ReadsTheChallengeRepositoryLayout) {
  testing::TempDir dir;
  World written;
  WriteChallengeLayout(dir.path(), 0, &written);
  const World loaded = BarnDataset(dir.path().string()).Load(0);
  EXPECT_EQ(loaded.id, "barn:0");
  ASSERT_EQ(loaded.cylinders.size(), written.cylinders.size());
  EXPECT_NEAR(loaded.cylinders[5].center.x, written.cylinders[5].center.x, 1e-6);
  EXPECT_EQ(loaded.path.cells, written.path.cells);
  EXPECT_DOUBLE_EQ(loaded.path.length, written.path.length);
  EXPECT_FALSE(loaded.grid.has_value());
}

TEST(BarnDatasetTest, ReadsThePackagedLayoutWithGrids) {
  BARN_REQUIRE_DATASET(data);
  const World world = BarnDataset(data).Load(0);
  EXPECT_EQ(world.cylinders.size(), 209u);
  ASSERT_TRUE(world.grid.has_value());
  EXPECT_EQ(world.grid->CountOccupied(), 113);
  EXPECT_EQ(world.path.cells.size(), 43u);
}

TEST(BarnDatasetTest, MissingDirectoryAndFilesAreNamed) {
  try {
    BarnDataset("/nonexistent/barn");
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/barn"), std::string::npos);
  }
  testing::TempDir empty;
  EXPECT_THROW(BarnDataset(empty.path().string()), std::runtime_error);

  testing::TempDir dir;
  World written;
  WriteChallengeLayout(dir.path(), 0, &written);
  const BarnDataset dataset(dir.path().string());
  try {
    dataset.Load(7);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("world_7"), std::string::npos) << error.what();
  }
  fs::remove(dir.path() / "path_files" / "path_0.npy");
  try {
    dataset.Load(0);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("path_0.npy"), std::string::npos) << error.what();
  }
}

TEST(BarnDatasetTest, MalformedWorldFileIsNamed) {
  testing::TempDir dir;
  World written;
  WriteChallengeLayout(dir.path(), 0, &written);
  std::ofstream(dir.path() / "world_0.world") << "<sdf><world><model name='x'>";
  try {
    BarnDataset(dir.path().string()).Load(0);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("world_0.world"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace barn
