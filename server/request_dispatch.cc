// How a request travels through RequestHandlers: decoding and dispatch by op, waiting
// behind its group's running request (group_queue.h), the jobs waiting on the workers
// (job_table.h) and their completion or failure, and what is answered when a worker is lost
// or the server stops. The ops' handlers are in request_handlers.cc.
#include <spdlog/spdlog.h>

#include "server/request_handlers.h"
#include "server/worker_replies.h"

namespace barn {

using wire::Packer;
using wire::RequestError;

std::string RequestHandlers::ConnectionOf(const std::string& peer) const {
  return connections_.connection_of ? connections_.connection_of(peer) : peer;
}

void RequestHandlers::WorkerLost(int slot, const std::string& why) {
  for (auto& [id, group] : groups_) {
    if (group.envs_of.count(slot) && !group.lost) {
      group.lost = true;
      group.lost_reason =
          "the worker hosting part of this env group died (" + why + "); make the group again";
    }
  }
  for (uint64_t tag : jobs_.WaitingOn(slot)) {
    Fail(tag, "worker_lost",
         "a worker died while serving this request (" + why + "); make the group again");
  }
}

void RequestHandlers::RunOrphans() {
  while (!orphans_.empty()) {
    const GroupQueue::Entry orphan = std::move(orphans_.front());
    orphans_.pop_front();
    Dispatch(orphan.peer, orphan.payload);
  }
}

void RequestHandlers::Handle(const std::string& peer, const std::string& payload) {
  try {
    Dispatch(peer, payload);
  } catch (const std::exception& error) {  // only a failing sink can land here
    spdlog::error("request of {} bytes could not be answered: {}", payload.size(), error.what());
  }
}

void RequestHandlers::Dispatch(const std::string& peer, const std::string& payload) {
  stats_.CountRequest();
  const auto start = std::chrono::steady_clock::now();
  const auto refuse = [&](const msgpack::object* id, const std::string& code,
                          const std::string& message) {
    stats_.CountError(code);
    sink_(peer, wire::ErrorReply(id, code, message));
  };
  if (payload.size() > limits_.max_message_bytes) {
    return refuse(nullptr, "too_large",
                  "request of " + std::to_string(payload.size()) + " bytes exceeds the limit of " +
                      std::to_string(limits_.max_message_bytes) + " (--max-message-bytes)");
  }
  msgpack::object_handle handle;
  try {
    handle = UnpackUntrusted(payload.data(), payload.size());
  } catch (const std::exception& error) {
    return refuse(nullptr, "bad_message", std::string("not a msgpack message: ") + error.what());
  }
  const msgpack::object& root = handle.get();
  if (root.type != msgpack::type::MAP)
    return refuse(nullptr, "bad_message", "a request must be a msgpack map");
  const MsgpackValue request(root, "");
  MsgpackValue field = request;
  const msgpack::object* id = request.Find("id", &field) ? &field.object() : nullptr;
  std::string op = "?";
  MsgpackValue op_value = request;
  if (request.Find("op", &op_value) && op_value.object().type == msgpack::type::STR)
    op = op_value.String();
  const Op* entry = nullptr;
  for (const Op& candidate : Ops()) {
    if (op == candidate.name) entry = &candidate;
  }
  MsgpackMap reply;
  Call call{peer, request, reply, {}, {}, 0};
  try {
    if (!entry) {
      request.Get("op").String();  // names a missing or non-string op
      std::string names;
      for (const Op& o : Ops()) names += (names.empty() ? "" : ", ") + std::string(o.name);
      throw RequestError("unknown_op", "unknown op '" + op + "' (" + names + ")");
    }
    if (entry->group_bound) {
      // Behind the group's running request, in order (the queue is bounded).
      auto it = groups_.find(request.Get("group").Integer());
      if (it != groups_.end() && it->second.busy) return queue_.Push(it->first, peer, payload);
    }
    if (op != "close" && connections_.queued_bytes) {
      const size_t queued = connections_.queued_bytes(ConnectionOf(peer));
      const size_t total = connections_.total_queued_bytes();
      if (queued > limits_.max_queued_bytes_per_peer || total > limits_.max_queued_bytes) {
        throw RequestError("limit_exceeded",
                           queued > limits_.max_queued_bytes_per_peer
                               ? std::to_string(queued) +
                                     " bytes of this connection's earlier replies are "
                                     "still unread (--max-queued-bytes-per-peer " +
                                     std::to_string(limits_.max_queued_bytes_per_peer) +
                                     "): read them first"
                               : std::to_string(total) +
                                     " bytes of replies are unread on this server "
                                     "(--max-queued-bytes): try again later");
      }
    }
    reply.AddValue("ok", true);
    if (id) reply.Add("id", [id](Packer& p) { p.pack(*id); });
    (this->*entry->handler)(call);
  } catch (const RequestError& error) {
    spdlog::debug("request {} failed: {} ({})", op, error.what(), error.code);
    refuse(id, error.code, error.what());
    return stats_.Record(entry ? op : "?", start);
  } catch (const std::invalid_argument& error) {
    refuse(id, "bad_request", error.what());
    return stats_.Record(entry ? op : "?", start);
  } catch (const std::exception& error) {
    spdlog::error("request {} failed unexpectedly: {}", op, error.what());
    refuse(id, "internal", error.what());
    return stats_.Record(entry ? op : "?", start);
  }
  if (call.worker_requests.empty()) {
    sink_(peer, reply.Bytes());
    stats_.Record(op, start);
    return RunOrphans();
  }
  Job job;
  job.peer = peer;
  if (id) job.id = std::make_shared<msgpack::object_handle>(msgpack::clone(*id));
  job.op = op;
  job.group = call.group;
  job.finish = std::move(call.finish);
  job.start = start;
  for (const auto& [slot, bytes] : call.worker_requests) job.waiting.insert(slot);
  const uint64_t tag = jobs_.Add(std::move(job));
  groups_.at(call.group).busy = true;
  for (const auto& [slot, bytes] : call.worker_requests) workers_.Send(slot, tag, bytes);
}

void RequestHandlers::OnWorkerReply(int slot, uint64_t tag, const std::string& reply) {
  // A closed or failed job's late replies are dropped, and so is every reply but the last.
  if (!jobs_.Answer(tag, slot, reply)) return;
  Job job = jobs_.Take(tag);
  const int64_t group = job.group;
  try {
    Complete(std::move(job));
  } catch (const std::exception& error) {
    // Only a failing reply sink can throw here; the group must not stay busy for ever.
    spdlog::error("completing a request: {}", error.what());
    Release(group);
  }
}

void RequestHandlers::Complete(Job job) {
  const WorkerReplies replies(job.replies);  // each reply unpacked once, for all uses
  std::map<int, std::pair<std::string, std::string>> failed;
  for (const auto& [slot, reply] : job.replies) {
    if (auto error = replies.Error(slot)) failed[slot] = *error;
  }
  const msgpack::object* id = job.id ? &job.id->get() : nullptr;
  auto group = groups_.find(job.group);
  std::string answer;
  if (failed.empty()) {
    MsgpackMap reply;
    reply.AddValue("ok", true);
    if (id) reply.Add("id", [id](Packer& p) { p.pack(*id); });
    try {
      job.finish(replies, reply);
      answer = reply.Bytes();
    } catch (const std::exception& error) {
      failed[-1] = {"internal", std::string("merging the workers' replies: ") + error.what()};
    }
  }
  if (!failed.empty()) {
    auto [code, message] = failed.begin()->second;
    const bool partial = failed.size() < job.replies.size() || failed.count(-1);
    if (job.op == "make" && group != groups_.end()) {
      // A group that failed to be made is forgotten; the parts that were made are closed.
      group->second.busy = false;
      DropGroup(job.group);
      group = groups_.end();
    } else if (partial && group != groups_.end()) {
      // Every part validates before it changes anything, and the handlers validate the
      // whole request first; a part failing where others succeeded is a bug, and the
      // group's envs no longer agree: it is retired rather than left half-changed.
      group->second.lost = true;
      group->second.lost_reason = "an earlier " + job.op + " failed on part of the group (" + code +
                                  ": " + message + "); make the group again";
      message += " (the request succeeded on the group's other workers: the group is retired)";
    }
    stats_.CountError(code);
    answer = wire::ErrorReply(id, code, message);
  }
  sink_(job.peer, std::move(answer));
  stats_.Record(job.op, job.start);
  RunOrphans();
  if (group != groups_.end()) Release(job.group);
}

void RequestHandlers::Fail(uint64_t tag, const std::string& code, const std::string& message) {
  Job job = jobs_.Take(tag);
  stats_.CountError(code);
  sink_(job.peer, wire::ErrorReply(job.id ? &job.id->get() : nullptr, code, message));
  stats_.Record(job.op, job.start);
  auto group = groups_.find(job.group);
  if (group == groups_.end()) return;
  if (job.op == "make") {
    // The parts made on the other workers are closed (a worker without one ignores it).
    group->second.busy = false;
    DropGroup(job.group);
    return RunOrphans();
  }
  Release(job.group);
}

void RequestHandlers::Release(int64_t group_id) {
  auto it = groups_.find(group_id);
  if (it == groups_.end()) return;
  it->second.busy = false;
  // Run the requests that waited, until one needs the workers again.
  while (true) {
    it = groups_.find(group_id);
    if (it == groups_.end() || it->second.busy) return;
    const std::optional<GroupQueue::Entry> next = queue_.Pop(group_id);
    if (!next) return;
    Dispatch(next->peer, next->payload);
  }
}

void RequestHandlers::FailAll(const std::string& code, const std::string& message) {
  for (uint64_t tag : jobs_.tags()) {
    if (!jobs_.contains(tag)) continue;
    const Job job = jobs_.Take(tag);
    stats_.CountError(code);
    sink_(job.peer, wire::ErrorReply(job.id ? &job.id->get() : nullptr, code, message));
  }
  for (auto& [group_id, group] : groups_) {
    for (const GroupQueue::Entry& queued : queue_.TakeAll(group_id)) {
      const std::string& peer = queued.peer;
      const std::string& payload = queued.payload;
      stats_.CountError(code);
      // The queued request's id, if it can be read.
      try {
        const msgpack::object_handle handle = msgpack::unpack(payload.data(), payload.size());
        MsgpackValue request(handle.get(), ""), request_id = request;
        sink_(peer,
              wire::ErrorReply(request.Find("id", &request_id) ? &request_id.object() : nullptr,
                               code, message));
      } catch (const std::exception&) {
        sink_(peer, wire::ErrorReply(nullptr, code, message));
      }
    }
    group.busy = false;
  }
}

void RequestHandlers::ReclaimIdleGroups() {
  const auto now = std::chrono::steady_clock::now();
  std::vector<int64_t> idle;
  for (const auto& [id, g] : groups_) {
    if (!g.busy && std::chrono::duration<double>(now - g.last_used).count() > limits_.idle_timeout)
      idle.push_back(id);
  }
  for (int64_t id : idle) {
    spdlog::info("reclaiming env group {} after {} s idle", id, limits_.idle_timeout);
    DropGroup(id);
  }
  RunOrphans();
}

}  // namespace barn
