// A make's world set, checked before any worker makes an env: its name parses and every
// world file in it loads (a malformed file is named then, not at some later reset). The
// result is kept per (set, dataset folder), so the check costs once per server run (the
// 300 BARN worlds take about 2 s).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>

namespace barn {

class WorldSetCheck {
 public:
  // The number of worlds in the set; throws wire::RequestError("bad_config") naming the set
  // and the world that does not load.
  int WorldCount(const std::string& world_set, const std::optional<std::string>& data_dir);

 private:
  std::map<std::pair<std::string, std::string>, int> checked_;
};

}  // namespace barn
