#ifndef ALTPILOT_COMMON_AUTH_TOKEN_AUTH_H_
#define ALTPILOT_COMMON_AUTH_TOKEN_AUTH_H_

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

// Bearer-token authentication with roles and a per-token rate limit, for the services apps call
// (the goal gateway's gRPC and REST APIs). Tokens come from a YAML file:
//
//   tokens:
//     - {token: "k7…", role: rider, name: phone-app}
//     - {token_sha256: "9f86d0…", role: operator, name: ops-desk, expires: "2027-06-30T00:00:00Z"}
//
// `token_sha256` is the hex SHA-256 of the token (`printf %s TOKEN | sha256sum`), so the file
// need not hold the secret; only hashes are kept in memory either way.
// Roles are ordered: an operator may do everything a rider may.
namespace altpilot::auth {

enum class Role { kRider = 1, kOperator = 2 };

std::string RoleName(Role role);

struct Principal {
  std::string name;
  Role role = Role::kRider;
};

struct TokenAuthOptions {
  // Requests per second per token, sustained, and the burst allowed above it (token bucket).
  double rate_per_s = 20.0;
  double burst = 40.0;
};

absl::Status ValidateTokenAuthOptions(const TokenAuthOptions& options);

// Thread-safe.
class TokenAuthenticator {
 public:
  static absl::StatusOr<std::unique_ptr<TokenAuthenticator>> FromFile(const std::string& path,
                                                                      const TokenAuthOptions& options);
  static absl::StatusOr<std::unique_ptr<TokenAuthenticator>> FromYaml(const std::string& yaml,
                                                                      const TokenAuthOptions& options);
  // A rider and an operator token drawn from the OS's random source, for a run without a tokens
  // file (they are printed for the person who started it, and die with the process).
  static std::unique_ptr<TokenAuthenticator> Ephemeral(const TokenAuthOptions& options, std::string* rider_token,
                                                       std::string* operator_token);

  // `authorization` is the header value ("Bearer <token>"). UNAUTHENTICATED when it is missing,
  // malformed, unknown or expired; PERMISSION_DENIED when the token's role is below `needed`;
  // RESOURCE_EXHAUSTED when the token is over its rate.
  absl::StatusOr<Principal> Authorize(std::string_view authorization, Role needed);

  size_t size() const { return tokens_.size(); }

 private:
  struct Entry {
    Principal principal;
    absl::Time expires = absl::InfiniteFuture();
  };
  struct Bucket {
    double level = 0;
    std::chrono::steady_clock::time_point at;
  };
  explicit TokenAuthenticator(const TokenAuthOptions& options) : options_(options) {}
  bool Take(const std::string& token_hash);

  const TokenAuthOptions options_;
  std::map<std::string, Entry, std::less<>> tokens_;  // by SHA-256 (hex); immutable after construction
  absl::Mutex mu_;
  std::map<std::string, Bucket> buckets_ ABSL_GUARDED_BY(mu_);  // by SHA-256 (hex)
};

// Lowercase hex SHA-256 of `text`.
std::string Sha256Hex(std::string_view text);

}  // namespace altpilot::auth

#endif  // ALTPILOT_COMMON_AUTH_TOKEN_AUTH_H_
