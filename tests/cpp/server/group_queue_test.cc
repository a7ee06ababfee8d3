#include "server/group_queue.h"

#include <gtest/gtest.h>

#include "server/wire.h"

namespace barn {
namespace {

ServerLimits SmallLimits() {
  ServerLimits limits;
  limits.max_requests_queued_per_group = 3;
  limits.max_queued_bytes_per_peer = 10;
  limits.max_queued_bytes = 16;
  return limits;
}

// Peers "a#1" and "a#2" are two keys of connection "a".
std::string ConnectionBeforeHash(const std::string& peer) { return peer.substr(0, peer.find('#')); }

TEST(GroupQueueTest, RequestsComeOutPerGroupInTheOrderTheyCame) {
  GroupQueue queue(SmallLimits(), nullptr);
  queue.Push(7, "a", "1");
  queue.Push(9, "b", "x");
  queue.Push(7, "c", "2");
  EXPECT_EQ(queue.waiting(7), 2u);
  EXPECT_EQ(queue.groups(), (std::vector<int64_t>{7, 9}));
  std::optional<GroupQueue::Entry> first = queue.Pop(7);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->peer, "a");
  EXPECT_EQ(first->payload, "1");
  EXPECT_EQ(queue.Pop(7)->payload, "2");
  EXPECT_FALSE(queue.Pop(7));
  EXPECT_EQ(queue.groups(), (std::vector<int64_t>{9}));
}

TEST(GroupQueueTest, RefusesPastTheLimitOfRequestsPerGroupNamingIt) {
  GroupQueue queue(SmallLimits(), nullptr);
  for (int k = 0; k < 3; ++k) queue.Push(1, "a", "r");
  try {
    queue.Push(1, "a", "r");
    FAIL() << "a fourth request was queued";
  } catch (const wire::RequestError& error) {
    EXPECT_EQ(error.code, "limit_exceeded");
    EXPECT_NE(std::string(error.what()).find("--max-requests-queued-per-group"), std::string::npos);
  }
  EXPECT_EQ(queue.waiting(1), 3u);
  queue.Push(2, "a", "r");  // another group has its own count
}

TEST(GroupQueueTest, CountsBytesPerConnectionAndInAllAndReleasesThem) {
  GroupQueue queue(SmallLimits(), ConnectionBeforeHash);
  queue.Push(1, "a#1", "123456");
  queue.Push(2, "a#2", "1234");  // 10 bytes for connection a: at its limit
  EXPECT_EQ(queue.bytes_of("a"), 10u);
  EXPECT_THROW(queue.Push(1, "a#1", "x"), wire::RequestError);
  queue.Push(1, "b", "123456");  // 16 in all: at the server's limit
  EXPECT_THROW(queue.Push(3, "c", "x"), wire::RequestError);
  EXPECT_EQ(queue.total_bytes(), 16u);
  EXPECT_EQ(queue.Pop(1)->connection, "a");
  EXPECT_EQ(queue.bytes_of("a"), 4u);
  queue.Push(3, "c", "x");
  std::deque<GroupQueue::Entry> rest = queue.TakeAll(1);
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(rest.front().peer, "b");
  EXPECT_EQ(queue.bytes_of("b"), 0u);
  EXPECT_EQ(queue.total_bytes(), 5u);
  EXPECT_TRUE(queue.TakeAll(1).empty());
}

}  // namespace
}  // namespace barn
