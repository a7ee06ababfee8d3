#include "server/data_roots.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "server/wire.h"
#include "tests/cpp/test_data.h"

namespace barn {
namespace {

namespace fs = std::filesystem;

// The message of the refusal for `requested`, with the requested path blanked.
std::string Refusal(const DataRoots& roots, const std::string& requested) {
  try {
    roots.Resolve(requested);
  } catch (const wire::RequestError& error) {
    EXPECT_EQ(error.code, "bad_config");
    std::string message = error.what();
    const std::string quoted = "'" + requested + "'";
    const size_t at = message.find(quoted);
    if (at != std::string::npos) message.replace(at, quoted.size(), "'X'");
    return message;
  }
  ADD_FAILURE() << requested << " was accepted";
  return "";
}

// Outside the served folders every refusal is alike (the server's file system is not the
// client's to probe); inside them, and for a relative path, the refusal says what is wrong.
TEST(DataRootsTest, AcceptsADatasetUnderARootAndSaysWhyAnythingElseIsRefused) {
  testing::TempDir temp;
  const fs::path root = temp.path() / "root", dataset = root / "barn",
                 outside = temp.path() / "out";
  fs::create_directories(dataset / "worlds");
  fs::create_directories(outside / "worlds");
  std::ofstream(dataset / "worlds" / "world_0.world") << "<sdf/>";
  std::ofstream(outside / "worlds" / "world_0.world") << "<sdf/>";
  fs::create_directory_symlink(outside, root / "escape");
  const DataRoots roots({root.string()});
  EXPECT_EQ(roots.Resolve(dataset.string()), fs::canonical(dataset).string());
  EXPECT_EQ(roots.Resolve((root / "barn" / ".." / "barn").string()),
            fs::canonical(dataset).string());
  const std::string outside_refusal = Refusal(roots, "/etc");
  EXPECT_NE(outside_refusal.find("is outside the folders this server serves (" +
                                 fs::canonical(root).string() + ")"),
            std::string::npos)
      << outside_refusal;
  for (const std::string& requested :
       {outside.string(), (root / "escape").string(), (dataset / ".." / ".." / "out").string(),
        std::string("/no/such/folder")}) {
    EXPECT_EQ(Refusal(roots, requested), outside_refusal) << requested;
  }
  EXPECT_NE(Refusal(roots, (root / "missing").string()).find("is not an existing folder"),
            std::string::npos);
  EXPECT_NE(Refusal(roots, root.string()).find("is not a BARN dataset folder: "),
            std::string::npos);
  for (const std::string& relative : {std::string("relative/barn"), std::string("")}) {
    const std::string why = Refusal(roots, relative);
    EXPECT_NE(why.find("is not an absolute path"), std::string::npos) << why;
  }
}

TEST(DataRootsTest, WithoutRootsNothingIsServedAndARootMustExist) {
  EXPECT_NE(Refusal(DataRoots({}), "/tmp").find("--data-root"), std::string::npos);
  EXPECT_THROW(DataRoots({"/no/such/folder"}), std::invalid_argument);
}

}  // namespace
}  // namespace barn
