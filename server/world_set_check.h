// A make's world set, checked before any worker makes an env: its name parses and every
// world file in it loads (a malformed file is named then, not at some later reset). Each
// (dataset folder, BARN world) is loaded once per server run (the 300 BARN worlds take
// about 2 s), and a set's name is at most kMaxWorldSetName characters, so that no make can
// keep the supervisor loading for long or grow its caches without bound.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace barn {

inline constexpr size_t kMaxWorldSetName = 4096;  // "barn:0,1,...,299" is 1,190

// What a make needs to know of its set.
struct CheckedWorldSet {
  int count = 0;         // worlds
  bool dynamic = false;  // moving obstacles (the renders are the arena's view)
};

class WorldSetCheck {
 public:
  // Throws wire::RequestError("bad_config") naming the set and the world that does not load.
  CheckedWorldSet Check(const std::string& world_set, const std::optional<std::string>& data_dir);

 private:
  std::set<std::pair<std::string, std::string>> loaded_;  // (folder, world id) that load
  std::map<std::pair<std::string, std::string>, CheckedWorldSet> checked_;  // (set, folder)
};

}  // namespace barn
