#include "server/curve_auth.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace barn {
namespace {

bool IsZ85Key(const std::string& key) {
  if (key.size() != 40) return false;
  uint8_t binary[32];
  return zmq_z85_decode(binary, key.c_str()) != nullptr;
}

std::string Trim(const std::string& text) {
  const auto first = std::find_if_not(text.begin(), text.end(), ::isspace);
  const auto last = std::find_if_not(text.rbegin(), text.rend(), ::isspace).base();
  return first < last ? std::string(first, last) : std::string();
}

}  // namespace

std::string Z85ToBinary(const std::string& key) {
  uint8_t binary[32];
  zmq_z85_decode(binary, key.c_str());
  return std::string(reinterpret_cast<const char*>(binary), 32);
}

bool IsLocalEndpoint(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0) return true;
  if (endpoint.rfind("tcp://", 0) != 0) return false;  // pgm, udp, ws, ...: not local
  std::string host = endpoint.substr(6);
  // A source address ("tcp://src;dst") names where packets leave from, not who may connect.
  if (host.find(';') != std::string::npos) host = host.substr(host.find(';') + 1);
  const size_t colon = host.rfind(':');
  if (colon == std::string::npos) return false;
  host = host.substr(0, colon);
  if (host == "localhost" || host == "[::1]" || host == "::1") return true;
  // 127.0.0.0/8
  return host.rfind("127.", 0) == 0 &&
         std::all_of(host.begin(), host.end(), [](char c) { return std::isdigit(c) || c == '.'; });
}

CurveKeyPair GenerateCurveKeyPair() {
  char public_key[41], secret_key[41];
  if (zmq_curve_keypair(public_key, secret_key) != 0)
    throw std::runtime_error("this libzmq has no CURVE support (built without libsodium)");
  return {public_key, secret_key};
}

void WriteCurveKeyPair(const std::string& dir, const std::string& name, const CurveKeyPair& keys) {
  if (name.empty() || name.find('/') != std::string::npos)
    throw std::runtime_error("keygen: the key name must be a plain file name, got '" + name + "'");
  std::filesystem::create_directories(dir);
  const std::string public_path = dir + "/" + name + ".key";
  const std::string secret_path = dir + "/" + name + ".key_secret";
  for (const std::string& path : {public_path, secret_path}) {
    if (std::filesystem::exists(path))
      throw std::runtime_error("keygen: " + path + " exists; not overwriting a key");
  }
  {
    std::ofstream secret(secret_path);
    ::chmod(secret_path.c_str(), 0600);  // before the key is in it
    secret << keys.secret_key << "\n";
    if (!secret) throw std::runtime_error("keygen: cannot write " + secret_path);
  }
  std::ofstream pub(public_path);
  pub << keys.public_key << "\n";
  if (!pub) throw std::runtime_error("keygen: cannot write " + public_path);
}

std::string ReadCurveKey(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("CURVE key " + path + ": cannot be read");
  std::stringstream text;
  text << file.rdbuf();
  const std::string key = Trim(text.str());
  if (!IsZ85Key(key))
    throw std::runtime_error("CURVE key " + path + ": not a 40-character Z85 key");
  return key;
}

std::set<std::string> ReadAuthorizedKeys(const std::string& path) {
  // One key file (a container secret), or a folder of *.key files.
  if (std::filesystem::is_regular_file(path)) return {ReadCurveKey(path)};
  if (!std::filesystem::is_directory(path))
    throw std::runtime_error("--curve-authorized-keys " + path + ": no such file or folder");
  std::set<std::string> keys;
  for (const auto& entry : std::filesystem::directory_iterator(path)) {
    if (entry.path().extension() == ".key") keys.insert(ReadCurveKey(entry.path().string()));
  }
  if (keys.empty())
    throw std::runtime_error("--curve-authorized-keys " + path + ": no *.key file in it");
  return keys;
}

}  // namespace barn
