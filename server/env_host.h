// A worker's share of the env groups: it makes faces, resets and steps them, loads frozen
// policies, and answers each request from the supervisor with arrays for its own envs.
// No sockets here, so that it can be tested in-process.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "envs/faces/env_face.h"
#include "server/wire.h"

namespace barn {

class EnvHost {
 public:
  // One request (a msgpack map, see server/worker_protocol in PROTOCOL.md); the reply bytes.
  // Never throws: failures become error replies.
  std::string Handle(const std::string& request);
  int env_count() const;
  // Whether the last request was the supervisor's "shutdown".
  bool shutdown_requested() const { return shutdown_requested_; }

 private:
  struct Env {
    int64_t index = 0;  // in the client's group (errors name it)
    std::unique_ptr<EnvFace> face;
    std::optional<uint64_t> pending_seed;  // from make, used by a first reset without a seed
    Observation obs;
    Info info;
    bool has_obs = false;
    bool ended = false;  // the last step terminated or truncated it: it needs a reset
  };
  struct Group {
    FaceSpec spec;
    std::vector<Env> envs;
  };

  std::string HandleParsed(const MsgpackValue& request);
  std::string Make(const MsgpackValue& request);
  std::string Reset(const MsgpackValue& request);
  std::string Step(const MsgpackValue& request);
  std::string LoadPolicy(const MsgpackValue& request);
  std::string Render(const MsgpackValue& request);
  Group& Find(const MsgpackValue& request);
  // Packs obs and info of every env of the group (plus step results when given).
  std::string Reply(const Group& group, const std::vector<StepOutcome>* outcomes) const;

  std::map<int64_t, Group> groups_;
  bool shutdown_requested_ = false;
};

}  // namespace barn
