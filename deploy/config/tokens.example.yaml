# Bearer tokens of the goal gateway (goal_gateway.auth.tokens_file). Roles: rider (resolve and
# submit goals, read landmarks) and operator (also add, edit and delete landmarks). Tokens are at
# least 16 printable characters; `expires` (RFC 3339) is optional. These are examples: make your
# own (e.g. `openssl rand -hex 24`) and keep the file private.
tokens:
  - {token: example-rider-token-change-me, role: rider, name: phone-app}
  - {token: example-operator-token-change-me, role: operator, name: ops-desk, expires: "2027-12-31T00:00:00Z"}
