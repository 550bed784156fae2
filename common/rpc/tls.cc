#include "common/rpc/tls.h"

#include <fstream>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"

namespace altpilot::rpc {
namespace {

struct ProcessTlsState {
  absl::Mutex mu;
  std::shared_ptr<const TlsConfig> tls ABSL_GUARDED_BY(mu);
};

ProcessTlsState& State() {
  static ProcessTlsState* state = new ProcessTlsState();  // never destroyed: used until exit
  return *state;
}

absl::StatusOr<std::string> ReadPem(const Config& c, const std::string& key) {
  auto path = c.GetString(key, "");
  if (!path.ok()) return path.status();
  if (path->empty()) return absl::InvalidArgumentError(absl::StrCat(key, " is required when tls: is configured"));
  std::ifstream in(*path);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(key, ": cannot read ", *path));
  std::stringstream s;
  s << in.rdbuf();
  if (s.str().find("-----BEGIN ") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(key, ": ", *path, " is not a PEM file"));
  }
  return s.str();
}

}  // namespace

absl::StatusOr<std::shared_ptr<const TlsConfig>> TlsConfigFrom(const Config& config) {
  if (!config.Has("tls")) return std::shared_ptr<const TlsConfig>();
  auto t = std::make_shared<TlsConfig>();
  auto ca = ReadPem(config, "tls.ca");
  if (!ca.ok()) return ca.status();
  auto cert = ReadPem(config, "tls.cert");
  if (!cert.ok()) return cert.status();
  auto key = ReadPem(config, "tls.key");
  if (!key.ok()) return key.status();
  t->ca_pem = *ca, t->cert_pem = *cert, t->key_pem = *key;
  auto loopback = config.GetBool("tls.plaintext_loopback", true);
  if (!loopback.ok()) return loopback.status();
  t->plaintext_loopback = *loopback;
  return std::shared_ptr<const TlsConfig>(std::move(t));
}

void SetProcessTls(std::shared_ptr<const TlsConfig> tls) {
  absl::MutexLock lock(&State().mu);
  State().tls = std::move(tls);
}

std::shared_ptr<const TlsConfig> ProcessTls() {
  absl::MutexLock lock(&State().mu);
  return State().tls;
}

bool IsLoopbackAddress(const std::string& address) {
  return absl::StartsWith(address, "127.") || absl::StartsWith(address, "[::1]") ||
         absl::StartsWith(address, "localhost:") || address == "localhost";
}

std::shared_ptr<grpc::ServerCredentials> ServerCredentialsFor(const std::string& address) {
  const auto tls = ProcessTls();
  if (!tls || (tls->plaintext_loopback && IsLoopbackAddress(address))) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions o(GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  o.pem_root_certs = tls->ca_pem;
  o.pem_key_cert_pairs.push_back({tls->key_pem, tls->cert_pem});
  return grpc::SslServerCredentials(o);
}

std::shared_ptr<grpc::ChannelCredentials> ChannelCredentialsFor(const std::string& address) {
  const auto tls = ProcessTls();
  if (!tls || (tls->plaintext_loopback && IsLoopbackAddress(address))) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions o;
  o.pem_root_certs = tls->ca_pem;
  o.pem_private_key = tls->key_pem;
  o.pem_cert_chain = tls->cert_pem;
  return grpc::SslCredentials(o);
}

}  // namespace altpilot::rpc
