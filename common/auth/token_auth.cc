#include "common/auth/token_auth.h"

#include <openssl/evp.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace altpilot::auth {
namespace {

constexpr size_t kMinTokenChars = 16;

std::string RandomToken() {
  std::random_device rd;
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::string t;
  for (int i = 0; i < 32; ++i) t.push_back(kAlphabet[rd() % (sizeof(kAlphabet) - 1)]);
  return t;
}

absl::StatusOr<Role> ParseRole(const std::string& s, size_t index) {
  if (s == "rider") return Role::kRider;
  if (s == "operator") return Role::kOperator;
  return absl::InvalidArgumentError(
      absl::StrCat("tokens[", index, "].role is '", s, "': it must be rider or operator"));
}

}  // namespace

std::string RoleName(Role role) { return role == Role::kOperator ? "operator" : "rider"; }

absl::Status ValidateTokenAuthOptions(const TokenAuthOptions& o) {
  if (!(o.rate_per_s > 0) || o.rate_per_s > 1e6) return absl::InvalidArgumentError("auth.rate_per_s must be in (0, 1e6]");
  if (!(o.burst >= 1) || o.burst > 1e6) return absl::InvalidArgumentError("auth.burst must be in [1, 1e6]");
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<TokenAuthenticator>> TokenAuthenticator::FromFile(const std::string& path,
                                                                                 const TokenAuthOptions& options) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read the tokens file ", path));
  std::stringstream text;
  text << in.rdbuf();
  auto a = FromYaml(text.str(), options);
  if (!a.ok()) return absl::Status(a.status().code(), absl::StrCat(path, ": ", a.status().message()));
  return a;
}

absl::StatusOr<std::unique_ptr<TokenAuthenticator>> TokenAuthenticator::FromYaml(const std::string& yaml,
                                                                                 const TokenAuthOptions& options) {
  if (auto s = ValidateTokenAuthOptions(options); !s.ok()) return s;
  std::unique_ptr<TokenAuthenticator> a(new TokenAuthenticator(options));
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("not YAML: ", e.what()));
  }
  // operator[] on a scalar or a sequence throws (a file of one word once aborted the gateway).
  const YAML::Node list = root.IsMap() ? root["tokens"] : YAML::Node();
  if (!list || !list.IsSequence() || list.size() == 0) {
    return absl::InvalidArgumentError("expected 'tokens:' with a list of {token, role, name}");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    if (!n.IsMap() || !n["role"] || (!n["token"] == !n["token_sha256"])) {
      return absl::InvalidArgumentError(absl::StrCat("tokens[", i, "] needs a role and one of token, token_sha256"));
    }
    Entry e;
    std::string token, hash;
    try {
      if (n["token"]) {
        token = n["token"].as<std::string>();
      } else {
        hash = absl::AsciiStrToLower(n["token_sha256"].as<std::string>());
      }
      auto role = ParseRole(n["role"].as<std::string>(), i);
      if (!role.ok()) return role.status();
      e.principal.role = *role;
      e.principal.name = n["name"] ? n["name"].as<std::string>() : absl::StrCat("token ", i);
      if (n["expires"]) {
        std::string err;
        if (!absl::ParseTime(absl::RFC3339_full, n["expires"].as<std::string>(), &e.expires, &err)) {
          return absl::InvalidArgumentError(absl::StrCat("tokens[", i, "].expires is not RFC 3339: ", err));
        }
      }
    } catch (const YAML::Exception& ex) {
      return absl::InvalidArgumentError(absl::StrCat("tokens[", i, "]: ", ex.what()));
    }
    if (hash.empty()) {
      if (token.size() < kMinTokenChars || std::any_of(token.begin(), token.end(), [](char c) {
            return !absl::ascii_isgraph(static_cast<unsigned char>(c));
          })) {
        return absl::InvalidArgumentError(
            absl::StrCat("tokens[", i, "].token must be at least ", kMinTokenChars, " printable characters, no spaces"));
      }
      hash = Sha256Hex(token);
    } else if (hash.size() != 64 || !std::all_of(hash.begin(), hash.end(), [](char c) {
                 return absl::ascii_isxdigit(static_cast<unsigned char>(c));
               })) {
      return absl::InvalidArgumentError(
          absl::StrCat("tokens[", i, "].token_sha256 must be 64 hex digits (printf %s TOKEN | sha256sum)"));
    }
    if (!a->tokens_.emplace(hash, e).second) {
      return absl::InvalidArgumentError(absl::StrCat("tokens[", i, "] repeats an earlier token"));
    }
  }
  return a;
}

std::unique_ptr<TokenAuthenticator> TokenAuthenticator::Ephemeral(const TokenAuthOptions& options,
                                                                  std::string* rider_token,
                                                                  std::string* operator_token) {
  std::unique_ptr<TokenAuthenticator> a(new TokenAuthenticator(options));
  *rider_token = RandomToken();
  *operator_token = RandomToken();
  a->tokens_[Sha256Hex(*rider_token)] = Entry{Principal{"rider (this run)", Role::kRider}, absl::InfiniteFuture()};
  a->tokens_[Sha256Hex(*operator_token)] =
      Entry{Principal{"operator (this run)", Role::kOperator}, absl::InfiniteFuture()};
  return a;
}

bool TokenAuthenticator::Take(const std::string& token_hash) {
  const auto now = std::chrono::steady_clock::now();
  absl::MutexLock lock(&mu_);
  auto [it, fresh] = buckets_.try_emplace(token_hash, Bucket{options_.burst, now});
  Bucket& b = it->second;
  if (!fresh) {
    const double dt = std::chrono::duration<double>(now - b.at).count();
    b.level = std::min(options_.burst, b.level + dt * options_.rate_per_s);
    b.at = now;
  }
  if (b.level < 1.0) return false;
  b.level -= 1.0;
  return true;
}

absl::StatusOr<Principal> TokenAuthenticator::Authorize(std::string_view authorization, Role needed) {
  if (authorization.empty()) {
    return absl::UnauthenticatedError("no token: send the header 'authorization: Bearer <token>'");
  }
  // Debian's abseil has its own string_view: go through std::string.
  const std::string header(authorization);
  const std::string kBearer = "bearer ";
  if (header.size() <= kBearer.size() || !absl::StartsWithIgnoreCase(header, kBearer)) {
    return absl::UnauthenticatedError("the authorization header must be 'Bearer <token>'");
  }
  const std::string token(absl::StripAsciiWhitespace(header.substr(kBearer.size())));
  // Looked up by hash: the comparison never touches the secret itself.
  const std::string hash = Sha256Hex(token);
  const auto it = tokens_.find(hash);
  if (it == tokens_.end()) return absl::UnauthenticatedError("unknown token");
  const Entry& e = it->second;
  if (absl::Now() >= e.expires) {
    return absl::UnauthenticatedError(
        absl::StrCat("the token '", e.principal.name, "' expired at ", absl::FormatTime(absl::RFC3339_sec, e.expires, absl::UTCTimeZone())));
  }
  if (static_cast<int>(e.principal.role) < static_cast<int>(needed)) {
    return absl::PermissionDeniedError(absl::StrCat("the ", RoleName(e.principal.role), " token '", e.principal.name,
                                                    "' may not do this: it needs the ", RoleName(needed), " role"));
  }
  if (!Take(hash)) {
    return absl::ResourceExhaustedError(absl::StrCat("too many requests for the token '", e.principal.name, "' (limit ",
                                                     options_.rate_per_s, "/s, burst ", options_.burst, "): retry later"));
  }
  return e.principal;
}

std::string Sha256Hex(std::string_view text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(text.data(), text.size(), digest, &n, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (unsigned int i = 0; i < n; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 0xf]);
  }
  return out;
}

}  // namespace altpilot::auth
