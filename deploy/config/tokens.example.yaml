# Bearer tokens of the goal gateway (goal_gateway.auth.tokens_file). Roles: rider (resolve and
# submit goals, read landmarks) and operator (also add, edit and delete landmarks). Tokens are at
# least 16 printable characters; `expires` (RFC 3339) is optional. These are examples: make your
# own (e.g. `openssl rand -hex 24`) and keep the file private, or give `token_sha256` (the hex
# SHA-256 of the token: `printf %s TOKEN | sha256sum`) so the file holds no secret.
tokens:
  - {token: example-rider-token-change-me, role: rider, name: phone-app}
  - {token: example-operator-token-change-me, role: operator, name: ops-desk, expires: "2027-12-31T00:00:00Z"}
  - {token_sha256: fbcfc0ebb39050159c6cdf525b53db97180638fc8ff931c0f1a08885293efbed, role: rider, name: kiosk}   # example-kiosk-token-change-me
