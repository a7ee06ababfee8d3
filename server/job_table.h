// The requests waiting on the workers, by the tag their worker requests carry: who asked,
// for which op and group, which workers have yet to answer and what the others answered,
// and how the client's reply is built once every part is in.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <msgpack.hpp>
#include <set>
#include <string>
#include <vector>

#include "common/msgpack_map_writer.h"

namespace barn {

class WorkerReplies;  // the workers' replies to one request, unpacked (worker_replies.h)

// Builds a successful reply from the workers' replies (after "ok"/"id"); may throw.
using JobFinish = std::function<void(const WorkerReplies& replies, MsgpackMap& reply)>;

struct Job {
  std::string peer;
  std::shared_ptr<msgpack::object_handle> id;  // echoed; null when the request had none
  std::string op;
  int64_t group = 0;
  std::set<int> waiting;               // the worker slots yet to answer
  std::map<int, std::string> replies;  // slot -> its reply
  JobFinish finish;
  std::chrono::steady_clock::time_point start;
};

class JobTable {
 public:
  // Adds a job waiting on the slots in job.waiting; its tag (1, 2, 3, ...: never reused).
  uint64_t Add(Job job);
  // The reply of worker `slot` to the job `tag`; true when the job now has every reply (take
  // it then). A tag no longer here or not waiting on that slot (a closed or failed job, or a
  // replaced worker) is ignored: false.
  bool Answer(uint64_t tag, int slot, std::string reply);
  // Removes and returns the job `tag`, which must be here (std::out_of_range otherwise).
  Job Take(uint64_t tag);
  bool contains(uint64_t tag) const { return jobs_.count(tag) > 0; }
  // The jobs waiting on `slot`, and all of them, by tag.
  std::vector<uint64_t> WaitingOn(int slot) const;
  std::vector<uint64_t> tags() const;
  int size() const { return static_cast<int>(jobs_.size()); }

 private:
  std::map<uint64_t, Job> jobs_;
  uint64_t next_tag_ = 1;
};

}  // namespace barn
