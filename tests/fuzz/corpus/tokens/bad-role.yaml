tokens: [{token: x, role: admin}]
