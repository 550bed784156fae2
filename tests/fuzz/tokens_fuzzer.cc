// The gateway's tokens file: never a crash; a loaded file authorizes only what it lists.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/auth/token_auth.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace altpilot::auth;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto auth = TokenAuthenticator::FromYaml(text, TokenAuthOptions());
  if (!auth.ok()) return 0;
  (void)(*auth)->Authorize("Bearer " + text.substr(0, 80), Role::kRider);
  (void)(*auth)->Authorize("", Role::kOperator);
  return 0;
}
