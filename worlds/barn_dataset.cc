#include "worlds/barn_dataset.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "worlds/sdf_world_file.h"

namespace barn {
namespace {

namespace fs = std::filesystem;

std::string FirstExisting(const std::string& root, std::initializer_list<std::string> candidates) {
  for (const std::string& relative : candidates) {
    const fs::path path = fs::path(root) / relative;
    std::error_code error;
    if (fs::is_regular_file(path, error)) return path.string();
  }
  return "";
}

}  // namespace

BarnDataset::BarnDataset(std::string root) : root_(std::move(root)) {
  std::error_code error;
  if (!fs::is_directory(root_, error)) {
    throw std::runtime_error("BARN dataset directory '" + root_ + "' does not exist");
  }
  if (WorldFile(0).empty()) {
    throw std::runtime_error("BARN dataset directory '" + root_ +
                             "' holds no world_0.world or worlds/world_0.world.gz; point "
                             "BARN_DATA_DIR at jackal_helper/worlds/BARN of the BARN challenge "
                             "repository");
  }
}

std::string BarnDataset::WorldFile(int index) const {
  const std::string name = "world_" + std::to_string(index) + ".world";
  return FirstExisting(root_, {name, name + ".gz", "worlds/" + name, "worlds/" + name + ".gz"});
}

std::string BarnDataset::PathFile(int index) const {
  const std::string name = "path_" + std::to_string(index) + ".npy";
  return FirstExisting(root_, {"path_files/" + name, "paths/" + name, name, "worlds/" + name});
}

std::string BarnDataset::GridFile(int index) const {
  const std::string name = "grid_" + std::to_string(index) + ".npy";
  return FirstExisting(root_, {"grids/" + name, "grid_files/" + name, name});
}

World BarnDataset::Load(int index) const {
  if (index < 0)
    throw std::runtime_error("BARN world index must be >= 0, got " + std::to_string(index));
  const std::string world_file = WorldFile(index);
  if (world_file.empty()) {
    throw std::runtime_error("BARN dataset '" + root_ + "' has no world_" + std::to_string(index) +
                             ".world(.gz)");
  }
  const std::string path_file = PathFile(index);
  if (path_file.empty()) {
    throw std::runtime_error("BARN dataset '" + root_ + "' has no path_" + std::to_string(index) +
                             ".npy (looked in path_files/, paths/ and beside the world files)");
  }
  World world;
  world.id = "barn:" + std::to_string(index);
  SdfObstacles obstacles = ReadSdfWorldFile(world_file);
  world.cylinders = std::move(obstacles.cylinders);
  world.walls = std::move(obstacles.walls);
  const std::string grid_file = GridFile(index);
  if (!grid_file.empty()) world.grid = OccupancyGrid::FromNpyFile(grid_file);
  world.path =
      MakeReferencePath(ReadPathCells(path_file), {world.start.x, world.start.y}, world.goal);
  if (world.path.cells.size() < 2) {
    throw std::runtime_error(path_file + ": a reference path needs at least 2 points");
  }
  return world;
}

std::optional<std::string> BarnDataDirFromEnvironment(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) return explicit_dir;
  const char* env = std::getenv("BARN_DATA_DIR");
  if (env && *env) return std::string(env);
  return std::nullopt;
}

}  // namespace barn
