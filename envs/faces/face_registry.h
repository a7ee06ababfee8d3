// The one table of env faces: each face's name, the gymnasium id the Python client
// registers for it, its spec and its factory. The server's hello, spec and make, the worker
// that builds faces and the client's env ids all read it; a new face is one row here.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "envs/faces/env_face.h"
#include "envs/faces/env_spec.h"

namespace barn {

struct FaceEntry {
  std::string name;     // "tuning": what make and spec requests name
  std::string env_id;   // "barn_gym/Tuning-v0": the id gymnasium.make takes
  std::string summary;  // one line for listings
  // The spec under a config; throws std::invalid_argument naming a bad config value.
  std::function<FaceSpec(const ConfigMap&)> spec;
  // A new face under a config; throws std::invalid_argument (or std::runtime_error for a
  // world set that cannot be read) naming the problem.
  std::function<std::unique_ptr<EnvFace>(const ConfigMap&)> make;
};

// Every face, in a fixed order.
const std::vector<FaceEntry>& Faces();
// The face of that name, or null.
const FaceEntry* FindFace(const std::string& name);
// "tuning, compensation": for error messages.
std::string FaceNames();

}  // namespace barn
