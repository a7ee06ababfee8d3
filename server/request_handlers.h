// What barn-server does with a client's request: decode it, dispatch it by its op through
// one table (which also names the ops in errors and in the stats), keep the env groups and
// where their envs live on the workers, and answer with one message. No sockets here: the
// supervisor passes in each request with its peer's routing id, and replies leave through
// the reply sink, at once or when the workers have answered. Nothing waits on a worker, so
// `ping`, `spec`, `stats` and other groups' requests are answered while a worker computes;
// a group's own requests run one at a time, in order.
//
// The requests waiting behind a group's running one are a GroupQueue, those waiting on the
// workers a JobTable; this class owns both and the group table.
//
// A group belongs to the connection that made it: its handle is a random 53-bit number,
// and the limits on groups and envs per connection count the groups a peer made. Every
// request is validated before any env changes; a request whose parts fail on some workers
// and succeed on others (a server bug: validation is complete) leaves the group unusable
// with a named error rather than half-changed.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "server/data_roots.h"
#include "server/group_queue.h"
#include "server/job_table.h"
#include "server/request_stats.h"
#include "server/server_limits.h"
#include "server/wire.h"
#include "server/worker_link.h"
#include "server/world_set_check.h"

namespace barn {

class RequestHandlers {
 public:
  // Where replies go: the peer's routing id and the reply bytes.
  using ReplySink = std::function<void(const std::string& peer, std::string reply)>;
  // What the supervisor knows about its connections, for the limits and the stats.
  struct ConnectionState {
    std::function<size_t(const std::string& peer)> queued_bytes;  // unread reply bytes
    std::function<size_t()> total_queued_bytes;
    std::function<int()> connections;
    // The connection a peer key belongs to (the limits count per connection; the
    // supervisor's keys also carry the reply framing). Default: the key itself.
    std::function<std::string(const std::string& peer)> connection_of;
  };

  RequestHandlers(WorkerLink& workers, ServerLimits limits, DataRoots data_roots, ReplySink sink,
                  ConnectionState connections = {});

  // One request of `peer`. Never throws: every failure becomes an error reply.
  void Handle(const std::string& peer, const std::string& payload);
  // A worker's reply to the request sent with `tag`.
  void OnWorkerReply(int slot, uint64_t tag, const std::string& reply);
  // The worker in `slot` died or hung: its groups can no longer be stepped, and the
  // requests waiting on it are answered "worker_lost".
  void WorkerLost(int slot, const std::string& why);
  // Closes the groups idle for longer than the idle timeout.
  void ReclaimIdleGroups();
  // Answers every request in flight or queued with this error (the server is stopping).
  void FailAll(const std::string& code, const std::string& message);
  int requests_in_flight() const { return jobs_.size(); }
  // Handles 1, 2, 3, ... instead of random ones, so that a fuzzer's requests can name the
  // groups its earlier requests made. Never in a server.
  void UseSequentialHandlesForFuzzing() { sequential_handles_ = true; }

 private:
  struct Group {
    std::string owner;  // the peer that made it
    std::string face;
    FaceSpec spec;
    int count = 0;
    int world_count = 0;
    size_t frame_bytes = 0;                      // of one render frame of its worlds
    std::vector<std::pair<int, int>> placement;  // env -> (worker slot, local index)
    std::map<int, std::vector<int>> envs_of;     // worker slot -> its envs (global indices)
    std::vector<bool> was_reset;                 // per env: stepping needs a first reset
    std::vector<bool> ended;                     // per env: its last step ended the episode
    bool lost = false;
    std::string lost_reason;
    bool busy = false;  // a request of the group is with the workers (others wait in queue_)
    std::chrono::steady_clock::time_point last_used;
  };
  using WorkerReplyMap = std::map<int, std::string>;
  // One request being handled: what an op's handler sees and what it leaves behind.
  struct Call {
    const std::string& peer;
    const MsgpackValue& request;
    MsgpackMap& reply;
    // Set by a handler that needs the workers: one request per slot, and what to do with
    // their replies (run only when every part succeeded).
    WorkerReplyMap worker_requests;
    JobFinish finish;
    int64_t group = 0;  // the group the worker requests are for (0: none)
    void Defer(int64_t group_id, WorkerReplyMap requests, JobFinish then) {
      group = group_id;
      worker_requests = std::move(requests);
      finish = std::move(then);
    }
  };
  using Handler = void (RequestHandlers::*)(Call& call);
  struct Op {
    const char* name;
    Handler handler;
    bool group_bound;  // runs after the group's earlier requests
  };
  static const std::vector<Op>& Ops();

  void Dispatch(const std::string& peer, const std::string& payload);
  void Hello(Call& call);
  void Ping(Call& call);
  void Spec(Call& call);
  void Make(Call& call);
  void Reset(Call& call);
  void Step(Call& call);
  void LoadPolicy(Call& call);
  void Render(Call& call);
  void Close(Call& call);
  void Stats(Call& call);

  Group& FindGroup(const MsgpackValue& request, int64_t* group_id);
  std::string ConnectionOf(const std::string& peer) const;
  int64_t NewGroupHandle() const;
  // Refuses a make that would pass a limit on groups or envs.
  void CheckCapacity(const std::string& peer, int64_t count) const;
  // A job's workers have all answered: reply, then run the group's queue.
  void Complete(Job job);
  // The job failed as a whole (its worker was lost, the server stops): the error is its reply.
  void Fail(uint64_t tag, const std::string& code, const std::string& message);
  void Release(int64_t group_id);
  // Forgets the group and tells its workers (no reply expected); requests queued behind it
  // become orphans, answered by RunOrphans after the current reply.
  void DropGroup(int64_t group_id);
  void RunOrphans();
  // Adds the workers' merged obs/info(/step) replies to the client's reply; after a step,
  // `ended` gets which envs terminated or truncated.
  static void MergeReplies(const Group& group, const WorkerReplies& replies,
                           std::vector<bool>* ended, MsgpackMap& reply);

  WorkerLink& workers_;
  ServerLimits limits_;
  DataRoots data_roots_;
  WorldSetCheck world_sets_;
  ReplySink sink_;
  ConnectionState connections_;
  std::map<int64_t, Group> groups_;
  GroupQueue queue_;                       // the requests waiting behind their groups' running ones
  JobTable jobs_;                          // the requests waiting on the workers
  std::deque<GroupQueue::Entry> orphans_;  // waited behind a group that was closed
  bool sequential_handles_ = false;
  mutable int64_t next_sequential_handle_ = 1;
  RequestStats stats_;
};

}  // namespace barn
