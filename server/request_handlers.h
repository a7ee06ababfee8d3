// What barn-server does with a client's request: decode it, dispatch it by its op through
// one table (which also names the ops in errors and in the stats), keep the env groups and
// where their envs live on the workers, and answer with one message. No sockets here: the
// supervisor passes in payloads and sends the replies.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "server/wire.h"
#include "server/worker_pool.h"

namespace barn {

struct RequestLimits {
  size_t max_message_bytes = 64u << 20;  // larger requests get "too_large" (up to twice this)
  int max_envs_per_group = 4096;
  double idle_timeout = 600;  // s without a request before a group is reclaimed
};

class RequestHandlers {
 public:
  RequestHandlers(WorkerPool& workers, RequestLimits limits);

  // One request's reply. Never throws: every failure becomes an error reply.
  std::string Handle(const std::string& payload);
  // The groups with envs on a worker that died can no longer be stepped (WorkerPool's lost
  // handler calls this).
  void WorkerLost(int slot, const std::string& why);
  // Closes the groups idle for longer than the idle timeout.
  void ReclaimIdleGroups();

  // Every op, in the order the table lists them.
  static std::vector<std::string> OpNames();

 private:
  struct Group {
    std::string face;
    FaceSpec spec;
    int count = 0;
    std::vector<std::pair<int, int>> placement;  // env -> (worker slot, local index)
    std::map<int, std::vector<int>> envs_of;     // worker slot -> its envs (global indices)
    bool lost = false;
    std::string lost_reason;
    std::chrono::steady_clock::time_point last_used;
  };
  struct Latency {
    static constexpr size_t kKept = 10000;
    std::vector<double> samples;  // us, the last kKept requests (a ring once full)
    long count = 0;
    double total = 0;
  };
  // An op's handler: the request and its id (echoed) to the reply's fields after "ok"/"id".
  using Handler = void (RequestHandlers::*)(const MsgpackValue& request, MsgpackMap& reply);
  struct Op {
    const char* name;
    Handler handler;
  };
  static const std::vector<Op>& Ops();

  std::string Dispatch(const MsgpackValue& request, const msgpack::object* id);
  void Hello(const MsgpackValue& request, MsgpackMap& reply);
  void Ping(const MsgpackValue& request, MsgpackMap& reply);
  void Spec(const MsgpackValue& request, MsgpackMap& reply);
  void Make(const MsgpackValue& request, MsgpackMap& reply);
  void Reset(const MsgpackValue& request, MsgpackMap& reply);
  void Step(const MsgpackValue& request, MsgpackMap& reply);
  void LoadPolicy(const MsgpackValue& request, MsgpackMap& reply);
  void Render(const MsgpackValue& request, MsgpackMap& reply);
  void Close(const MsgpackValue& request, MsgpackMap& reply);
  void Stats(const MsgpackValue& request, MsgpackMap& reply);

  Group& FindGroup(const MsgpackValue& request, int64_t* group_id);
  // Forgets the group and tells its workers (the group must exist).
  void CloseGroup(int64_t group_id);
  // Adds the workers' merged obs/info(/step) replies to the client's reply.
  void MergeReplies(const Group& group, const std::map<int, std::string>& replies, bool step,
                    MsgpackMap& reply);

  WorkerPool& workers_;
  RequestLimits limits_;
  std::map<int64_t, Group> groups_;
  int64_t next_group_ = 1;
  long requests_ = 0, errors_ = 0, env_steps_ = 0;
  std::map<std::string, Latency> latency_;
};

}  // namespace barn
