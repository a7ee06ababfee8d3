// Named world sets: what `--worlds SET` accepts everywhere.
//   barn:all    the 300 BARN worlds          barn:test   0, 6, ..., 294 (BARN's local test set)
//   barn:train  the other 250                barn:N[,M...] listed BARN worlds
//   barn:val    1, 7, ..., 295: 50 of barn:train held out for validation
//   barn:fit    barn:train without barn:val (200)
//   gen:SEED:COUNT  COUNT generated worlds   default     the embedded default (gen:0:50)
//   dyna:LEVEL:SEED:COUNT[:linear]  COUNT generated dynamic worlds (DynaBARN family, level
//               easy, medium or hard; obstacles on Gazebo's spline paths, or straight ones)
//   dyna:all    20 worlds of each level (dyna:easy:0:20, dyna:medium:0:20, dyna:hard:0:20)
//   dyna:all:SEED:COUNT[:linear]  COUNT worlds of each level with SEED, level by level
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "worlds/dyna_generator.h"
#include "worlds/world.h"

namespace barn {

// The embedded default set: generated, so the project runs without the dataset.
inline constexpr uint64_t kDefaultWorldSeed = 0;
inline constexpr int kDefaultWorldCount = 50;

class WorldSet {
 public:
  // Parses a set name. Throws std::invalid_argument naming what is wrong. `data_dir` is
  // needed only for barn:* sets (a clear error says how to provide it otherwise).
  static WorldSet Parse(const std::string& name, const std::optional<std::string>& data_dir);

  const std::string& name() const { return name_; }
  // Whether its worlds are dynamic (moving obstacles: drawn in the arena's view).
  bool dynamic() const { return !dyna_.empty(); }
  int size() const;
  // The world's id without loading it, e.g. "barn:6" or "gen:0:3".
  std::string WorldId(int position) const;
  // Loads or generates the world at `position` (0-based within the set).
  World Load(int position) const;

 private:
  std::string name_;
  bool is_barn_ = false;
  std::string data_dir_;
  std::vector<int> barn_indices_;
  uint64_t gen_seed_ = 0;
  int gen_count_ = 0;
  // Dynamic worlds: one (level, seed, count) run of indexes per part, in order.
  struct DynaPart {
    DynaLevel level;
    uint64_t seed;
    int count;
  };
  std::vector<DynaPart> dyna_;
  MotionLaw law_ = MotionLaw::kSpline;
  // The part and the index within it of a dynamic set's world.
  std::pair<const DynaPart*, int> DynaAt(int position) const;
};

// World `index` of generated set `seed` as a full world (id "gen:SEED:INDEX").
World GeneratedWorldModel(uint64_t seed, int index);

}  // namespace barn
