#include "server/bind_endpoint.h"

#include <arpa/inet.h>
#include <net/if.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace barn {
namespace {

bool IsIpv4(const std::string& host) {
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1;
}

bool IsBracketedIpv6(const std::string& host) {
  if (host.size() < 3 || host.front() != '[' || host.back() != ']') return false;
  in6_addr address{};
  return inet_pton(AF_INET6, host.substr(1, host.size() - 2).c_str(), &address) == 1;
}

bool IsPort(const std::string& port) {
  if (port == "*") return true;
  if (port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](unsigned char c) { return std::isdigit(c); }))
    return false;
  return std::stoi(port) <= 65535;  // 0, like *, asks the system for a free port
}

[[noreturn]] void Refuse(const std::string& endpoint, const std::string& why) {
  throw std::invalid_argument("--bind " + endpoint + ": " + why);
}

}  // namespace

void CheckBindEndpoint(const std::string& endpoint) {
  const std::string forms =
      "expected tcp://ADDRESS:PORT (e.g. tcp://127.0.0.1:5555), ipc://PATH or inproc://NAME";
  for (const char* scheme : {"ipc://", "inproc://"}) {
    const std::string prefix = scheme;
    if (endpoint.rfind(prefix, 0) == 0) {
      if (endpoint.size() == prefix.size()) Refuse(endpoint, "the " + prefix + " name is empty");
      return;
    }
  }
  if (endpoint.rfind("tcp://", 0) != 0) Refuse(endpoint, forms);
  std::string rest = endpoint.substr(6);
  // ZeroMQ's "tcp://SOURCE;ADDRESS:PORT" form: the address bound is after the semicolon.
  if (const size_t semicolon = rest.find(';'); semicolon != std::string::npos)
    rest = rest.substr(semicolon + 1);
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos) Refuse(endpoint, "no port; " + forms);
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  if (!IsPort(port)) Refuse(endpoint, "the port '" + port + "' is not 0-65535 or *");
  if (host == "*" || IsIpv4(host) || IsBracketedIpv6(host)) return;
  if (!host.empty() && if_nametoindex(host.c_str()) != 0) return;  // an interface, e.g. eth0
  const std::string loopback =
      host == "localhost" ? " (for the loopback: tcp://127.0.0.1:" + port + ")" : "";
  Refuse(endpoint, "ZeroMQ binds to an address, * or a network interface of this machine, and '" +
                       host + "' is none of these; host names are not looked up on bind" +
                       loopback);
}

}  // namespace barn
