#include "server/world_set_check.h"

#include <stdexcept>

#include "server/wire.h"
#include "worlds/world_set.h"

namespace barn {

int WorldSetCheck::WorldCount(const std::string& world_set,
                              const std::optional<std::string>& data_dir) {
  const auto key = std::make_pair(world_set, data_dir.value_or(""));
  if (auto it = checked_.find(key); it != checked_.end()) return it->second;
  WorldSet set;
  try {
    set = WorldSet::Parse(world_set, data_dir);
  } catch (const std::exception& error) {
    throw wire::RequestError("bad_config", error.what());
  }
  // Generated worlds are made from their seed and cannot be malformed; a dataset's files can.
  if (world_set.rfind("barn:", 0) == 0) {
    for (int i = 0; i < set.size(); ++i) {
      try {
        set.Load(i);
      } catch (const std::exception& error) {
        throw wire::RequestError("bad_config", "world set '" + world_set + "': " + set.WorldId(i) +
                                                   " does not load: " + error.what());
      }
    }
  }
  checked_[key] = set.size();
  return set.size();
}

}  // namespace barn
