// Runs e2e.mjs against the mock gateway (test/mock_server.mjs): the full flow (with the findings
// layer, E2E_FINDINGS=require: the mock lists one finding of each kind); a mission that
// fails (e2e.mjs must fail, naming the reason); a bad token; and an unreachable gateway (the mock
// is stopped once the page says "page-loaded").
// Screenshots go to test-output/. Ends with "N passed, N failed"; exit 0 only when all passed.
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, '..', 'test-output');
mkdirSync(out, { recursive: true });
const TOKENS = { RIDER_TOKEN: 'mock-rider-token', OPERATOR_TOKEN: 'mock-operator-token' };

function startMock(extraEnv = {}) {
  const child = spawn(process.execPath, [join(here, 'mock_server.mjs')], {
    env: { ...process.env, PORT: '0', ...TOKENS, ...extraEnv }, stdio: ['ignore', 'pipe', 'inherit'],
  });
  return new Promise((resolve, reject) => {
    let seen = '';
    child.stdout.on('data', (chunk) => {
      seen += chunk;
      const m = seen.match(/mock gateway on (http:\/\/\S+)/);
      if (m) resolve({ child, url: m[1] });
    });
    child.on('exit', (code) => reject(new Error(`the mock gateway exited (${code}) before listening`)));
  });
}

function runE2e(name, env, onLine = () => {}) {
  const t0 = Date.now();
  const child = spawn(process.execPath, [join(here, 'e2e.mjs')], { env: { ...process.env, ...env },
                                                                   stdio: ['ignore', 'pipe', 'pipe'] });
  const lines = [];
  let partial = '';
  let stderr = '';
  child.stderr.on('data', (chunk) => {
    stderr += chunk;
    process.stderr.write(chunk);
  });
  child.stdout.on('data', (chunk) => {
    const parts = (partial + chunk).split('\n');
    partial = parts.pop();
    for (const line of parts) {
      lines.push(line);
      console.log(`  ${name} | ${line}`);
      onLine(line);
    }
  });
  return new Promise((resolve) => child.on('exit', (code) => resolve({ code, lines, stderr, s: (Date.now() - t0) / 1000 })));
}

const cases = [
  ['full', async () => {
    const mock = await startMock();
    try {
      const r = await runE2e('full', { ...TOKENS, DASHBOARD_URL: mock.url, SCREENSHOT: join(out, 'mock-full.png'),
                                       TIMEOUT_S: '60', E2E_FINDINGS: 'require' });
      if (r.code === 0 && !r.lines.some((l) => /^landmark-id: \S+/.test(l))) r.code = 1;
      return r;
    } finally {
      mock.child.kill('SIGTERM');
    }
  }],
  ['failed-mission', async () => {
    const mock = await startMock({ MOCK_FAIL_AFTER_S: '4' });
    try {
      const r = await runE2e('failed-mission', { ...TOKENS, DASHBOARD_URL: mock.url, TIMEOUT_S: '30',
                                                 SCREENSHOT: join(out, 'mock-failed-mission.png') });
      const named = /FAIL: .*FAILED: localization lost for 60 m \(mock\)/.test(r.stderr);
      console.log(`  failed-mission | e2e.mjs exited ${r.code}${named ? ', naming the reason' : ' without the reason'}`);
      return { ...r, code: r.code === 1 && named ? 0 : 1 };
    } finally {
      mock.child.kill('SIGTERM');
    }
  }],
  ['bad-token', async () => {
    const mock = await startMock();
    try {
      return await runE2e('bad-token', { DASHBOARD_URL: mock.url, E2E_MODE: 'bad-token',
                                         SCREENSHOT: join(out, 'mock-bad-token.png') });
    } finally {
      mock.child.kill('SIGTERM');
    }
  }],
  ['unreachable', async () => {
    const mock = await startMock();
    try {
      return await runE2e('unreachable', { ...TOKENS, DASHBOARD_URL: mock.url, E2E_MODE: 'unreachable', TIMEOUT_S: '30',
                                           SCREENSHOT: join(out, 'mock-unreachable.png') },
                          (line) => { if (line === 'page-loaded') mock.child.kill('SIGTERM'); });
    } finally {
      mock.child.kill('SIGTERM');
    }
  }],
];

let passed = 0;
let failed = 0;
for (const [name, run] of cases) {
  const r = await run().catch((e) => ({ code: 1, s: 0, error: e }));
  if (r.error) console.error(`  ${name} | ${r.error.message}`);
  const ok = r.code === 0;
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name} (${r.s.toFixed(1)} s)`);
  if (ok) passed += 1;
  else failed += 1;
}
console.log(`screenshots: ${out}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
