#include "server/data_roots.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "server/wire.h"
#include "worlds/barn_dataset.h"

namespace barn {
namespace {

// Whether `path` is `root` or lies below it (both canonical).
bool Within(const std::filesystem::path& path, const std::filesystem::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (r->empty()) continue;  // the trailing "" of a root written with a final slash
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

}  // namespace

DataRoots::DataRoots(const std::vector<std::string>& roots) {
  for (const std::string& root : roots) {
    std::error_code error;
    const std::filesystem::path canonical = std::filesystem::canonical(root, error);
    if (error || !std::filesystem::is_directory(canonical)) {
      throw std::invalid_argument("--data-root " + root + ": not an existing folder");
    }
    roots_.push_back(canonical.string());
  }
}

std::string DataRoots::Resolve(const std::string& requested) const {
  std::string allowed;
  for (const std::string& root : roots_) allowed += (allowed.empty() ? "" : ", ") + root;
  const auto refuse = [&requested](const std::string& why) {
    return wire::RequestError("bad_config", "data_dir '" + requested + "' " + why);
  };
  if (roots_.empty())
    throw refuse("cannot be served: this server serves no dataset (start it with --data-root DIR)");
  if (requested.empty() || requested.front() != '/') {
    throw refuse(
        "is not an absolute path: the server resolves no relative path (its working folder is "
        "not the client's); give the folder as the server sees it, under " +
        allowed);
  }
  // Whether the folder exists is said only inside the served folders: outside them the
  // server's file system is not the client's to probe.
  const auto inside = [this](const std::filesystem::path& path) {
    return std::any_of(roots_.begin(), roots_.end(),
                       [&path](const std::string& root) { return Within(path, root); });
  };
  const std::string outside = "is outside the folders this server serves (" + allowed + ")";
  std::error_code error;
  // First the path as written (without following links that do not exist yet), then, once
  // it exists, where its links lead: a link inside a root may point out of it.
  const std::filesystem::path lexical = std::filesystem::weakly_canonical(requested, error);
  if (error || !inside(lexical)) throw refuse(outside);
  const std::filesystem::path canonical = std::filesystem::canonical(requested, error);
  if (error || !std::filesystem::is_directory(canonical, error) || error)
    throw refuse("is not an existing folder");
  if (!inside(canonical)) throw refuse(outside);
  try {
    BarnDataset check(canonical.string());
  } catch (const std::exception& why) {
    throw refuse("is not a BARN dataset folder: " + std::string(why.what()));
  }
  return canonical.string();
}

}  // namespace barn
