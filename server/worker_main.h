// A worker process: binds its private ipc endpoint (given by the supervisor), serves the
// supervisor's tagged requests with one EnvHost, and publishes a heartbeat from a thread of
// its own every kWorkerHeartbeatSeconds, so that the supervisor tells a busy worker from a
// stopped or frozen one. Exits when told to or when the supervisor is gone.
#pragma once

#include <string>

namespace barn {

int RunWorker(const std::string& endpoint, const std::string& id);

}  // namespace barn
