#include "server/connection_gate.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <thread>
#include <zmq_addon.hpp>

namespace barn {
namespace {

TEST(ConnectionGateTest, TheCapLeavesRoomForTheWorkers) {
  EXPECT_EQ(ConnectionCapForFileLimit(1024, 20000, 2), 1024);
  EXPECT_EQ(ConnectionCapForFileLimit(1024, 200, 2), 200 - 64 - 16);
  EXPECT_EQ(ConnectionCapForFileLimit(1024, 50, 2), 1);  // never zero
}

TEST(ConnectionGateTest, RaisingTheFileLimitNeverLowersIt) {
  rlimit before{};
  getrlimit(RLIMIT_NOFILE, &before);
  EXPECT_GE(RaiseFileLimit(), static_cast<long>(before.rlim_cur));
}

// Clients connect over tcp to a guarded ROUTER; the gate admits `cap` of them.
TEST(ConnectionGateTest, AdmitsUpToTheCapAndCountsDisconnections) {
  zmq::context_t context;
  ConnectionGate gate(context, std::nullopt, 3);
  zmq::socket_t router(context, zmq::socket_type::router);
  router.set(zmq::sockopt::zap_domain, "test");
  router.set(zmq::sockopt::linger, 0);
  gate.Watch(router);
  router.bind("tcp://127.0.0.1:*");
  const std::string endpoint = router.get(zmq::sockopt::last_endpoint);
  std::vector<zmq::socket_t> clients;
  for (int k = 0; k < 5; ++k) {
    clients.emplace_back(context, zmq::socket_type::dealer);
    clients.back().set(zmq::sockopt::linger, 0);
    clients.back().set(zmq::sockopt::reconnect_ivl, 60000);  // no retry within the test
    clients.back().connect(endpoint);
  }
  const auto serve_for = [&](double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      std::vector<zmq::pollitem_t> items;
      gate.AddPollItems(&items);
      zmq::poll(items.data(), items.size(), std::chrono::milliseconds(10));
      gate.Service();
    }
  };
  serve_for(1.0);
  EXPECT_EQ(gate.admitted(), 3);
  EXPECT_EQ(gate.refused(), 2);
  EXPECT_EQ(gate.connections(), 3);  // the refused ones are gone
  clients.clear();
  serve_for(0.5);
  EXPECT_EQ(gate.connections(), 0);
}

}  // namespace
}  // namespace barn
