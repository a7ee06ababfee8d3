#include "server/world_set_check.h"

#include <stdexcept>

#include "server/wire.h"
#include "worlds/world_set.h"

namespace barn {

CheckedWorldSet WorldSetCheck::Check(const std::string& world_set,
                                     const std::optional<std::string>& data_dir) {
  if (world_set.size() > kMaxWorldSetName) {
    throw wire::RequestError("bad_config", "world_set of " + std::to_string(world_set.size()) +
                                               " characters: at most " +
                                               std::to_string(kMaxWorldSetName));
  }
  const std::string folder = data_dir.value_or("");
  const auto key = std::make_pair(world_set, folder);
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
      const auto world = std::make_pair(folder, set.WorldId(i));
      if (loaded_.count(world)) continue;
      try {
        set.Load(i);
        loaded_.insert(world);
      } catch (const std::exception& error) {
        throw wire::RequestError("bad_config", "world set '" + world_set + "': " + set.WorldId(i) +
                                                   " does not load: " + error.what());
      }
    }
  }
  if (checked_.size() >= 1024) checked_.clear();  // a bound; checking again is cheap
  return checked_[key] = {set.size(), set.dynamic()};
}

}  // namespace barn
