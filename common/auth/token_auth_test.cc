#include "common/auth/token_auth.h"

#include <gtest/gtest.h>

#include "absl/strings/ascii.h"

namespace altpilot::auth {
namespace {

constexpr char kTokens[] = R"(
tokens:
  - {token: rider-token-0123456789, role: rider, name: app}
  - {token: operator-token-0123456789, role: operator, name: ops}
  - {token: expired-token-0123456789, role: operator, name: old, expires: "2020-01-01T00:00:00Z"}
)";

TEST(TokenAuth, RolesAreOrdered) {
  auto a = TokenAuthenticator::FromYaml(kTokens, {});
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ((*a)->size(), 3u);
  auto p = (*a)->Authorize("Bearer rider-token-0123456789", Role::kRider);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->name, "app");
  EXPECT_EQ((*a)->Authorize("Bearer rider-token-0123456789", Role::kOperator).status().code(),
            absl::StatusCode::kPermissionDenied);
  EXPECT_TRUE((*a)->Authorize("bearer operator-token-0123456789", Role::kRider).ok());
  EXPECT_TRUE((*a)->Authorize("Bearer operator-token-0123456789", Role::kOperator).ok());
}

TEST(TokenAuth, MissingUnknownMalformedAndExpiredAreUnauthenticated) {
  auto a = TokenAuthenticator::FromYaml(kTokens, {});
  ASSERT_TRUE(a.ok());
  for (const char* header : {"", "rider-token-0123456789", "Basic abc", "Bearer ", "Bearer nope-nope-nope-nope"}) {
    EXPECT_EQ((*a)->Authorize(header, Role::kRider).status().code(), absl::StatusCode::kUnauthenticated) << header;
  }
  auto expired = (*a)->Authorize("Bearer expired-token-0123456789", Role::kRider);
  EXPECT_EQ(expired.status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_NE(expired.status().message().find("expired"), std::string::npos);
}

TEST(TokenAuth, RateLimitPerToken) {
  TokenAuthOptions o;
  o.rate_per_s = 0.001;  // effectively no refill during the test
  o.burst = 3;
  auto a = TokenAuthenticator::FromYaml(kTokens, o);
  ASSERT_TRUE(a.ok());
  for (int i = 0; i < 3; ++i) EXPECT_TRUE((*a)->Authorize("Bearer rider-token-0123456789", Role::kRider).ok());
  EXPECT_EQ((*a)->Authorize("Bearer rider-token-0123456789", Role::kRider).status().code(),
            absl::StatusCode::kResourceExhausted);
  // Another token has its own bucket.
  EXPECT_TRUE((*a)->Authorize("Bearer operator-token-0123456789", Role::kRider).ok());
}

TEST(TokenAuth, BadFilesAreRefusedWithTheReason) {
  EXPECT_FALSE(TokenAuthenticator::FromYaml("tokens: [", {}).ok());
  EXPECT_FALSE(TokenAuthenticator::FromYaml("tokens: []", {}).ok());
  EXPECT_FALSE(TokenAuthenticator::FromYaml("tokens: [{token: short, role: rider}]", {}).ok());
  auto bad_role = TokenAuthenticator::FromYaml("tokens: [{token: long-enough-token-123, role: admin}]", {});
  ASSERT_FALSE(bad_role.ok());
  EXPECT_NE(bad_role.status().message().find("rider or operator"), std::string::npos);
  EXPECT_FALSE(TokenAuthenticator::FromYaml(
                   "tokens: [{token: long-enough-token-123, role: rider}, {token: long-enough-token-123, role: rider}]", {})
                   .ok());
  EXPECT_FALSE(TokenAuthenticator::FromFile("/nonexistent/tokens.yaml", {}).ok());
  TokenAuthOptions bad;
  bad.rate_per_s = 0;
  EXPECT_FALSE(TokenAuthenticator::FromYaml(kTokens, bad).ok());
}

TEST(TokenAuth, HashedTokensWorkWithoutTheSecretInTheFile) {
  // Known answer (FIPS 180-2 "abc").
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string secret = "ops-desk-secret-0123456789";
  auto a = TokenAuthenticator::FromYaml(
      "tokens:\n  - {token_sha256: " + Sha256Hex(secret) + ", role: operator, name: ops}\n"
      "  - {token_sha256: " + absl::AsciiStrToUpper(Sha256Hex("rider-secret-0123456789")) + ", role: rider}\n", {});
  ASSERT_TRUE(a.ok()) << a.status();
  auto p = (*a)->Authorize("Bearer " + secret, Role::kOperator);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->name, "ops");
  EXPECT_TRUE((*a)->Authorize("Bearer rider-secret-0123456789", Role::kRider).ok());  // hex case does not matter
  EXPECT_EQ((*a)->Authorize("Bearer " + Sha256Hex(secret), Role::kRider).status().code(),
            absl::StatusCode::kUnauthenticated);  // the hash itself is not a token
  auto short_hash = TokenAuthenticator::FromYaml("tokens: [{token_sha256: abc123, role: rider}]", {});
  ASSERT_FALSE(short_hash.ok());
  EXPECT_NE(short_hash.status().message().find("64 hex digits"), std::string::npos);
  auto both = TokenAuthenticator::FromYaml(
      "tokens: [{token: long-enough-token-123, token_sha256: " + Sha256Hex("x") + ", role: rider}]", {});
  EXPECT_FALSE(both.ok());
  // The same token given in the clear and hashed is a repeat.
  EXPECT_FALSE(TokenAuthenticator::FromYaml("tokens: [{token: long-enough-token-123, role: rider}, {token_sha256: " +
                                                Sha256Hex("long-enough-token-123") + ", role: operator}]",
                                            {})
                   .ok());
}

TEST(TokenAuth, EphemeralTokensAreDistinctAndWork) {
  std::string rider, op;
  auto a = TokenAuthenticator::Ephemeral({}, &rider, &op);
  EXPECT_NE(rider, op);
  EXPECT_GE(rider.size(), 32u);
  EXPECT_TRUE(a->Authorize("Bearer " + rider, Role::kRider).ok());
  EXPECT_FALSE(a->Authorize("Bearer " + rider, Role::kOperator).ok());
  EXPECT_TRUE(a->Authorize("Bearer " + op, Role::kOperator).ok());
}

}  // namespace
}  // namespace altpilot::auth
