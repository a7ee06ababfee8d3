// The public BARN dataset on disk. Two layouts are read:
//  - the challenge repository's jackal_helper/worlds/BARN: world_N.world + path_files/path_N.npy
//  - the packaged copy: worlds/world_N.world.gz + paths/path_N.npy + grids/grid_N.npy
// (path files may also lie beside the world files; grids are optional).
#pragma once

#include <optional>
#include <string>

#include "worlds/world.h"

namespace barn {

inline constexpr int kBarnWorldCount = 300;

class BarnDataset {
 public:
  // Throws std::runtime_error when `root` is not a directory holding world_0.world(.gz).
  explicit BarnDataset(std::string root);

  const std::string& root() const { return root_; }

  // Loads world N: cylinders from its world file, the path and (if present) the grid.
  // Throws naming the missing or malformed file.
  World Load(int index) const;

  // File locations for world N (empty when not found).
  std::string WorldFile(int index) const;
  std::string PathFile(int index) const;
  std::string GridFile(int index) const;

 private:
  std::string root_;
};

// The dataset directory to use: `explicit_dir` when given, else $BARN_DATA_DIR, else none.
std::optional<std::string> BarnDataDirFromEnvironment(const std::string& explicit_dir = "");

}  // namespace barn
