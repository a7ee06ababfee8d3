#include "server/reply_ledger.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

TEST(ReplyLedgerTest, BytesCountAgainstTheirPeerUntilTheMessageIsReleased) {
  ReplyLedger ledger;
  {
    zmq::message_t a = ledger.Message("a", std::string(1000, 'x'));
    zmq::message_t b = ledger.Message("b", std::string(10, 'y'));
    EXPECT_EQ(ledger.queued("a"), 1000u);
    EXPECT_EQ(ledger.queued("b"), 10u);
    EXPECT_EQ(ledger.total(), 1010u);
    EXPECT_EQ(a.to_string(), std::string(1000, 'x'));
  }
  EXPECT_EQ(ledger.queued("a"), 0u);
  EXPECT_EQ(ledger.total(), 0u);
}

TEST(ReplyLedgerTest, AMessageSentToNobodyIsReleased) {
  ReplyLedger ledger;
  zmq::context_t context;
  zmq::socket_t router(context, zmq::socket_type::router);
  router.bind("inproc://ledger-test");
  zmq::message_t message = ledger.Message("gone", std::string(500, 'z'));
  router.send(zmq::buffer(std::string("no-such-peer")), zmq::send_flags::sndmore);
  router.send(message, zmq::send_flags::dontwait);  // ROUTER drops it
  EXPECT_EQ(ledger.queued("gone"), 0u);
}

}  // namespace
}  // namespace barn
