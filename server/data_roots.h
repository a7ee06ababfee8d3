// Which dataset folders a client may name as `data_dir`: only folders under the roots the
// server was started with (--data-root; by default the server's own $BARN_DATA_DIR), after
// resolving symbolic links and "..". Every refusal (outside the roots, missing, not a BARN
// dataset) is one and the same error, so that a remote client cannot probe the server's
// file system with it.
#pragma once

#include <string>
#include <vector>

namespace barn {

class DataRoots {
 public:
  // Throws std::invalid_argument naming a root that is not an existing folder.
  explicit DataRoots(const std::vector<std::string>& roots);
  // The canonical folder for a client's `data_dir`; throws wire::RequestError("bad_config")
  // with one message for every refusal.
  std::string Resolve(const std::string& requested) const;
  const std::vector<std::string>& roots() const { return roots_; }

 private:
  std::vector<std::string> roots_;  // canonical, absolute
};

}  // namespace barn
