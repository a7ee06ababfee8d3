// A worker process's main loop: it serves an EnvHost over a DEALER socket connected to the
// supervisor's private endpoint, one request at a time, until told to shut down or until
// its parent goes away.
#pragma once

#include <string>

namespace barn {

int RunWorker(const std::string& endpoint, const std::string& id);

}  // namespace barn
