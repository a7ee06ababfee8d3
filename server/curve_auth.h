// Who may talk to a barn-server that listens beyond this machine: ZeroMQ CURVE encryption
// of the client socket, and a ZAP handler (RFC 27) that admits only the client public keys
// found in an authorised-keys folder. Keys are Z85 text files of 40 characters:
// `barn-server keygen DIR` writes NAME.key (public) and NAME.key_secret (secret, mode 0600).
// A bind is local when it is ipc://, inproc:// or tcp on a loopback address; anything else
// needs CURVE keys or an explicit --insecure-public-bind.
#pragma once

#include <atomic>
#include <set>
#include <string>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

namespace barn {

// Whether a ZeroMQ endpoint only accepts peers on this machine.
bool IsLocalEndpoint(const std::string& endpoint);

struct CurveKeyPair {
  std::string public_key;  // Z85, 40 characters
  std::string secret_key;  // Z85, 40 characters
};
// A new key pair; throws std::runtime_error when libzmq has no CURVE.
CurveKeyPair GenerateCurveKeyPair();
// Writes DIR/NAME.key and DIR/NAME.key_secret (creating DIR); refuses to overwrite. Throws
// std::runtime_error naming the file on failure.
void WriteCurveKeyPair(const std::string& dir, const std::string& name, const CurveKeyPair& keys);
// Reads one Z85 key file (surrounding whitespace ignored); throws std::runtime_error naming
// the file when it is missing or not a 40-character Z85 key.
std::string ReadCurveKey(const std::string& path);
// The public keys (Z85) of every *.key file in the folder `path`, or the one key in the file
// `path`; throws std::runtime_error naming the path or a bad file.
std::set<std::string> ReadAuthorizedKeys(const std::string& path);

// The ZAP handler: a thread answering libzmq's authentication requests for the sockets of
// `context` whose zap_domain is set, admitting the CURVE clients whose public key is in
// `authorized` and refusing every other request. Stops (and joins) on destruction.
class ZapHandler {
 public:
  ZapHandler(zmq::context_t& context, std::set<std::string> authorized_z85);
  ~ZapHandler();
  ZapHandler(const ZapHandler&) = delete;
  ZapHandler& operator=(const ZapHandler&) = delete;
  long admitted() const { return admitted_; }
  long refused() const { return refused_; }

 private:
  void Serve();

  zmq::context_t& context_;
  std::set<std::string> authorized_;  // 32-byte binary keys
  std::atomic<bool> stop_{false};
  std::atomic<long> admitted_{0}, refused_{0};
  zmq::socket_t socket_;
  std::thread thread_;
};

}  // namespace barn
