tokens:
  - {token: rider-token-for-the-test, role: rider, name: app}
  - {token_sha256: 2bb80d537b1da3e38bd30361aa855686bde0eacd7162fef6a25fe97bf527a25b, role: operator, name: ops, expires: "2031-01-01T00:00:00Z"}
