#include "server/curve_auth.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

namespace barn {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path() / ("barn_curve_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(CurveAuthTest, OnlyLoopbackAndIpcBindsAreLocal) {
  for (const char* local :
       {"tcp://127.0.0.1:5555", "tcp://127.0.0.1:*", "tcp://localhost:1", "tcp://[::1]:5555",
        "tcp://127.1.2.3:9", "ipc:///tmp/barn", "inproc://x"}) {
    EXPECT_TRUE(IsLocalEndpoint(local)) << local;
  }
  for (const char* public_bind :
       {"tcp://0.0.0.0:5555", "tcp://*:5555", "tcp://eth0:5555", "tcp://10.0.0.5:5555",
        "tcp://127.evil.example:1", "tcp://127.0.0.1;10.0.0.5:5555", "udp://127.0.0.1:5",
        "tcp://127.0.0.1"}) {
    EXPECT_FALSE(IsLocalEndpoint(public_bind)) << public_bind;
  }
}

TEST(CurveAuthTest, KeygenWritesAPairThatReadsBack) {
  const std::string dir = TempDir("keygen");
  const CurveKeyPair keys = GenerateCurveKeyPair();
  WriteCurveKeyPair(dir, "server", keys);
  EXPECT_EQ(ReadCurveKey(dir + "/server.key"), keys.public_key);
  EXPECT_EQ(ReadCurveKey(dir + "/server.key_secret"), keys.secret_key);
  struct stat info {};
  ASSERT_EQ(::stat((dir + "/server.key_secret").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0077, 0u);  // the secret is the owner's alone
  EXPECT_THROW(WriteCurveKeyPair(dir, "server", keys), std::runtime_error);  // no overwrite
  EXPECT_THROW(WriteCurveKeyPair(dir, "../x", keys), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(CurveAuthTest, AuthorisedKeysComeFromAFolderOrOneFile) {
  const std::string dir = TempDir("authorized");
  WriteCurveKeyPair(dir, "a", GenerateCurveKeyPair());
  WriteCurveKeyPair(dir, "b", GenerateCurveKeyPair());
  EXPECT_EQ(ReadAuthorizedKeys(dir).size(), 2u);  // the *.key files, not the secrets
  EXPECT_EQ(ReadAuthorizedKeys(dir + "/a.key").size(), 1u);
  EXPECT_THROW(ReadAuthorizedKeys(dir + "/missing"), std::runtime_error);
  const std::string bad = dir + "/bad/c.key";
  std::filesystem::create_directories(dir + "/bad");
  std::ofstream(bad) << "not a key\n";
  try {
    ReadAuthorizedKeys(dir + "/bad");
    FAIL() << "a bad key file must be refused";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("c.key: not a 40-character Z85 key"),
              std::string::npos)
        << error.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace barn
