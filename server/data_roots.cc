#include "server/data_roots.h"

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
  const wire::RequestError refusal(
      "bad_config",
      "data_dir '" + requested + "' is not a BARN dataset folder this server serves (" +
          (roots_.empty() ? std::string("it serves none: start it with --data-root DIR")
                          : "folders under its --data-root: " + allowed) +
          ")");
  if (requested.empty() || requested.front() != '/') throw refusal;
  std::error_code error;
  const std::filesystem::path canonical = std::filesystem::canonical(requested, error);
  if (error) throw refusal;
  bool inside = false;
  for (const std::string& root : roots_) inside = inside || Within(canonical, root);
  if (!inside) throw refusal;
  try {
    BarnDataset check(canonical.string());
  } catch (const std::exception&) {
    throw refusal;
  }
  return canonical.string();
}

}  // namespace barn
