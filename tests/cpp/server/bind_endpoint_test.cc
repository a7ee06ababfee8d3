#include "server/bind_endpoint.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace barn {
namespace {

std::string Refusal(const std::string& endpoint) {
  try {
    CheckBindEndpoint(endpoint);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

TEST(BindEndpointTest, AddressesWildcardsInterfacesAndIpcAreAccepted) {
  for (const char* endpoint :
       {"tcp://127.0.0.1:5555", "tcp://0.0.0.0:1", "tcp://*:65535", "tcp://127.0.0.1:*",
        "tcp://[::1]:5555", "tcp://lo:5555", "tcp://127.0.0.1;10.0.0.5:5555",
        "ipc:///tmp/barn.sock", "inproc://barn"}) {
    EXPECT_EQ(Refusal(endpoint), "") << endpoint;
  }
}

TEST(BindEndpointTest, AHostNameIsRefusedWithTheLoopbackAddressToUse) {
  const std::string why = Refusal("tcp://localhost:5555");
  EXPECT_NE(why.find("--bind tcp://localhost:5555"), std::string::npos) << why;
  EXPECT_NE(why.find("host names are not looked up"), std::string::npos) << why;
  EXPECT_NE(why.find("tcp://127.0.0.1:5555"), std::string::npos) << why;
  EXPECT_NE(Refusal("tcp://example.org:80").find("'example.org' is none of these"),
            std::string::npos);
}

TEST(BindEndpointTest, AMissingSchemeOrPortOrABadPortIsNamed) {
  EXPECT_NE(Refusal("localhost:5555").find("expected tcp://ADDRESS:PORT"), std::string::npos);
  EXPECT_NE(Refusal("udp://127.0.0.1:5").find("expected tcp://ADDRESS:PORT"), std::string::npos);
  EXPECT_NE(Refusal("tcp://127.0.0.1").find("no port"), std::string::npos);
  EXPECT_EQ(Refusal("tcp://127.0.0.1:0"), "");  // any free port, as *
  EXPECT_NE(Refusal("tcp://127.0.0.1:70000").find("the port '70000' is not 0-65535 or *"),
            std::string::npos);
  EXPECT_NE(Refusal("tcp://127.0.0.1:http").find("'http'"), std::string::npos);
  EXPECT_NE(Refusal("ipc://").find("is empty"), std::string::npos);
}

}  // namespace
}  // namespace barn
