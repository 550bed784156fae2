#ifndef ALTPILOT_COMMON_RPC_TLS_H_
#define ALTPILOT_COMMON_RPC_TLS_H_

#include <memory>
#include <string>

#include <grpcpp/security/credentials.h>
#include <grpcpp/security/server_credentials.h>

#include "absl/status/statusor.h"
#include "common/config.h"

// Transport security between car and edge: mutual TLS from PEM files in the config's `tls:`
// section (scripts/make-test-certs.sh makes a test CA and node certificates):
//   tls.ca    the CA that signs every node's certificate (peers must present one it signed)
//   tls.cert  this node's certificate (used as server and as client), tls.key its key
//   tls.plaintext_loopback (default true): servers on and channels to 127.0.0.0/8, ::1 and
//             localhost stay plaintext — inside the car nothing crosses a wire.
// It is process-wide, so every service and client of a binary follows one config: the same
// binaries, different files. No `tls:` section: everything plaintext (loopback development).
namespace altpilot::rpc {

struct TlsConfig {
  std::string ca_pem, cert_pem, key_pem;  // contents, not paths
  bool plaintext_loopback = true;
};

// Reads the files named in `config` (its tls: section); nullopt-like empty pointer when there is
// no tls section. INVALID_ARGUMENT naming the file that cannot be read or is not PEM.
absl::StatusOr<std::shared_ptr<const TlsConfig>> TlsConfigFrom(const Config& config);

// Sets (or clears, with nullptr) the process-wide TLS used by MakeChannel and ServerRunner.
void SetProcessTls(std::shared_ptr<const TlsConfig> tls);
std::shared_ptr<const TlsConfig> ProcessTls();

// True for "127.x.x.x:port", "[::1]:port", "localhost:port".
bool IsLoopbackAddress(const std::string& address);

// Credentials for a server on / a channel to `address` under the process-wide TLS.
std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const std::string& address);
std::shared_ptr<grpc::ChannelCredentials> ChannelCredentialsFor(const std::string& address);

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_TLS_H_
