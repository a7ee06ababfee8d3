#include "server/group_queue.h"

#include "server/wire.h"

namespace barn {

using wire::RequestError;

GroupQueue::GroupQueue(const ServerLimits& limits, ConnectionOf connection_of)
    : limits_(limits), connection_of_(std::move(connection_of)) {}

void GroupQueue::Push(int64_t group, const std::string& peer, const std::string& payload) {
  const size_t queued = waiting(group);
  if (static_cast<int>(queued) >= limits_.max_requests_queued_per_group) {
    throw RequestError("limit_exceeded", "env group " + std::to_string(group) + " already has " +
                                             std::to_string(queued) +
                                             " requests waiting (--max-requests-queued-per-group)");
  }
  std::string connection = connection_of_ ? connection_of_(peer) : peer;
  if (bytes_of(connection) + payload.size() > limits_.max_queued_bytes_per_peer ||
      total_bytes_ + payload.size() > limits_.max_queued_bytes) {
    throw RequestError("limit_exceeded",
                       "the requests waiting behind running ones would pass "
                       "--max-queued-bytes-per-peer or --max-queued-bytes: wait for "
                       "the replies");
  }
  bytes_by_connection_[connection] += payload.size();
  total_bytes_ += payload.size();
  waiting_[group].push_back(Entry{peer, payload, std::move(connection)});
}

void GroupQueue::Release(const Entry& entry) {
  auto it = bytes_by_connection_.find(entry.connection);
  it->second -= entry.payload.size();
  if (it->second == 0) bytes_by_connection_.erase(it);
  total_bytes_ -= entry.payload.size();
}

std::optional<GroupQueue::Entry> GroupQueue::Pop(int64_t group) {
  auto it = waiting_.find(group);
  if (it == waiting_.end()) return std::nullopt;
  Entry entry = std::move(it->second.front());
  it->second.pop_front();
  if (it->second.empty()) waiting_.erase(it);
  Release(entry);
  return entry;
}

std::deque<GroupQueue::Entry> GroupQueue::TakeAll(int64_t group) {
  auto it = waiting_.find(group);
  if (it == waiting_.end()) return {};
  std::deque<Entry> entries = std::move(it->second);
  waiting_.erase(it);
  for (const Entry& entry : entries) Release(entry);
  return entries;
}

size_t GroupQueue::waiting(int64_t group) const {
  auto it = waiting_.find(group);
  return it == waiting_.end() ? 0 : it->second.size();
}

std::vector<int64_t> GroupQueue::groups() const {
  std::vector<int64_t> ids;
  for (const auto& [id, entries] : waiting_) ids.push_back(id);
  return ids;
}

size_t GroupQueue::bytes_of(const std::string& connection) const {
  auto it = bytes_by_connection_.find(connection);
  return it == bytes_by_connection_.end() ? 0 : it->second;
}

}  // namespace barn
