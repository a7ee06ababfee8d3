#include "server/server_limits.h"

#include <stdexcept>
#include <string>

#include "common/number_text.h"

namespace barn {
namespace {

void Positive(double value, const char* flag) {
  if (!(value > 0)) {
    throw std::invalid_argument(std::string(flag) + " must be positive, got " + NumberText(value));
  }
}

void AtMost(double small, const char* small_flag, double large, const char* large_flag) {
  if (small > large) {
    throw std::invalid_argument(std::string(small_flag) + " (" + std::to_string(small) +
                                ") cannot exceed " + large_flag + " (" + std::to_string(large) +
                                ")");
  }
}

}  // namespace

void ServerLimits::Validate() const {
  Positive(static_cast<double>(max_message_bytes), "--max-message-bytes");
  Positive(static_cast<double>(max_reply_bytes), "--max-reply-bytes");
  Positive(max_envs_per_group, "--max-envs-per-group");
  Positive(max_groups_per_connection, "--max-groups-per-connection");
  Positive(max_envs_per_connection, "--max-envs-per-connection");
  Positive(max_groups, "--max-groups");
  Positive(max_envs, "--max-envs");
  Positive(static_cast<double>(max_queued_bytes_per_peer), "--max-queued-bytes-per-peer");
  Positive(static_cast<double>(max_queued_bytes), "--max-queued-bytes");
  Positive(max_requests_queued_per_group, "--max-requests-queued-per-group");
  Positive(max_connections, "--max-connections");
  Positive(idle_timeout, "--idle-timeout");
  AtMost(max_envs_per_group, "--max-envs-per-group", max_envs_per_connection,
         "--max-envs-per-connection");
  AtMost(max_envs_per_connection, "--max-envs-per-connection", max_envs, "--max-envs");
  AtMost(max_groups_per_connection, "--max-groups-per-connection", max_groups, "--max-groups");
  AtMost(static_cast<double>(max_queued_bytes_per_peer), "--max-queued-bytes-per-peer",
         static_cast<double>(max_queued_bytes), "--max-queued-bytes");
}

}  // namespace barn
