// What --bind accepts, checked before anything starts: ZeroMQ's own refusals ("No such
// device" for tcp://localhost:5555, "Invalid argument" for a missing scheme) do not say
// what was wrong, nor which endpoint.
#pragma once

#include <string>

namespace barn {

// Throws std::invalid_argument naming `endpoint` and the fix when it is not
// tcp://ADDRESS:PORT (ADDRESS an IPv4 or bracketed IPv6 address, * or a network interface
// of this machine; PORT 1-65535, or 0 or * for any free one), ipc://PATH or inproc://NAME.
void CheckBindEndpoint(const std::string& endpoint);

}  // namespace barn
