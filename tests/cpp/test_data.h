// Where tests find the real BARN dataset: $BARN_DATA_DIR, else ../shared/barn beside the
// repository (as CI lays it out). Tests that need it skip when neither exists.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace barn::testing {

inline std::string BarnDataDirForTests() {
  if (const char* env = std::getenv("BARN_DATA_DIR"); env && *env) return env;
  const std::filesystem::path beside =
      std::filesystem::path(BARN_SOURCE_DIR) / ".." / "shared" / "barn";
  std::error_code error;
  if (std::filesystem::is_directory(beside / "worlds", error)) return beside.string();
  return "";
}

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    const auto base = std::filesystem::temp_directory_path();
    for (int i = 0;; ++i) {
      path_ = base / ("barn_test_" + std::to_string(::getpid()) + "_" + std::to_string(i));
      if (std::filesystem::create_directory(path_)) break;
    }
  }
  ~TempDir() {
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace barn::testing

#define BARN_REQUIRE_DATASET(dir)                                 \
  const std::string dir = ::barn::testing::BarnDataDirForTests(); \
  if (dir.empty()) GTEST_SKIP() << "BARN dataset not found (set BARN_DATA_DIR)"
