// The keys of ZeroMQ CURVE, which encrypts a barn-server's client socket when it listens
// beyond this machine (server/connection_gate.h admits only the client public keys found in
// an authorised-keys folder). Keys are Z85 text files of 40 characters:
// `barn-server keygen DIR` writes NAME.key (public) and NAME.key_secret (secret, mode 0600).
// A bind is local when it is ipc://, inproc:// or tcp on a loopback address; anything else
// needs CURVE keys or an explicit --insecure-public-bind.
#pragma once

#include <set>
#include <string>
#include <zmq.hpp>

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
// A 40-character Z85 key as its 32 bytes.
std::string Z85ToBinary(const std::string& key);

}  // namespace barn
