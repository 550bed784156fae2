// Helpers for e2e.mjs: launching Debian's Chromium through playwright-core, polling waits with a
// clear failure message, the gateway's REST API from node, and picking a clickable road point.
import { chromium } from 'playwright-core';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export class Failure extends Error {}

const started = Date.now();
export function step(text) {
  console.log(`[${((Date.now() - started) / 1000).toFixed(1).padStart(6)} s] ${text}`);
}

export async function launch(executablePath) {
  const userDataDir = await mkdtemp(join(tmpdir(), 'dashboard-e2e-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath, headless: true, viewport: { width: 1440, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const page = context.pages()[0] ?? await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`uncaught: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  const close = async () => {
    await context.close().catch(() => {});
    await rm(userDataDir, { recursive: true, force: true }).catch(() => {});
  };
  return { page, problems, close };
}

// Polls probe() (async, returns {done, fail?, detail?}) until done; fail ends it at once.
export async function waitFor(what, probe, timeoutS, intervalMs = 150) {
  const deadline = Date.now() + timeoutS * 1000;
  let last = {};
  for (;;) {
    last = (await probe()) ?? {};
    if (last.fail) throw new Failure(`${what}: ${last.fail}`);
    if (last.done) return last;
    if (Date.now() > deadline) {
      throw new Failure(`timed out after ${timeoutS} s waiting for ${what}${last.detail ? ` (last seen: ${last.detail})` : ''}`);
    }
    await new Promise((r) => setTimeout(r, intervalMs));
  }
}

export const text = (page, testId) => page.getByTestId(testId).first().innerText({ timeout: 5000 }).catch(() => '');

export function withToken(url, token) {
  const u = new URL(url);
  if (token) u.searchParams.set('token', token);
  return u.toString();
}

// GET on the gateway's REST API, from node (not through the page), as the given token.
export async function rest(baseUrl, path, token) {
  const res = await fetch(new URL(`/v1${path}`, baseUrl), { headers: { Authorization: `Bearer ${token}` } });
  const body = await res.text();
  if (!res.ok) throw new Failure(`GET /v1${path} answered ${res.status}: ${body.trim().slice(0, 300)}`);
  return JSON.parse(body);
}

// A call to the gateway's REST API from node that may fail: {status, body} (body: parsed JSON,
// or the text when it is not JSON).
export async function call(baseUrl, method, path, token) {
  const res = await fetch(new URL(`/v1${path}`, baseUrl), { method, headers: { Authorization: `Bearer ${token}` } });
  const text = await res.text();
  try {
    return { status: res.status, body: JSON.parse(text) };
  } catch {
    return { status: res.status, body: text };
  }
}

export async function landmarksTagged(baseUrl, token, tag) {
  const answer = await rest(baseUrl, '/landmarks?limit=100000', token);
  return (answer.landmarks ?? []).filter((l) => l.tag === tag);
}

// A road's midpoint, as a pixel of the map container, well inside the view and away from markers
// (a click there reaches the map, not a marker); the clearance shrinks on a crowded map.
// Runs in the page; skip = how many such points to pass over.
export async function roadPoint(page, skip = 0) {
  const found = await page.evaluate(([skipCount, clearancePx]) => {
    const { map } = window.__dashboard;
    const size = map.getSize();
    const taken = [...document.querySelectorAll('.landmark, .vehicle-arrow, .goal-marker, .landmark-hit, .finding-marker')]
      .map((node) => node.getBoundingClientRect());
    const box = map.getContainer().getBoundingClientRect();
    const center = { x: size.x / 2, y: size.y / 2 };
    for (const clearance of clearancePx) {
      const options = [];
      for (const p of window.__dashboard.roadMidpoints()) {
        if (!Number.isFinite(p.x)) continue;
        const px = map.latLngToContainerPoint([p.y, p.x]);
        if (px.x < 60 || px.y < 80 || px.x > size.x - 60 || px.y > size.y - 40) continue;  // controls, popup room
        const clear = taken.every((r) => Math.hypot(box.left + px.x - (r.left + r.width / 2),
                                                    box.top + px.y - (r.top + r.height / 2)) > clearance);
        if (clear) options.push({ x: p.x, y: p.y, px: px.x, py: px.y, d: Math.hypot(px.x - center.x, px.y - center.y) });
      }
      options.sort((a, b) => a.d - b.d);
      if (options.length) return options[Math.min(skipCount, options.length - 1)];
    }
    return null;
  }, [skip, [30, 18, 10]]);
  if (!found) throw new Failure('no road midpoint is visible and clear of markers to click on');
  return found;
}
