// End-to-end test of the dashboard in headless Chromium, against a running gateway (or the mock).
//
//   DASHBOARD_URL=http://127.0.0.1:PORT/ RIDER_TOKEN=… OPERATOR_TOKEN=… SCREENSHOT=/tmp/d.png node test/e2e.mjs
//
// Optional: GOAL_TEXT (default "take me somewhere I can sit"), TIMEOUT_S (300: for the drive),
// EXPECT_ARRIVED (1; 0 = the drive only has to start and move), CHROMIUM (/usr/bin/chromium),
// E2E_MODE=unreachable (see unreachable()) or E2E_MODE=bad-token (BAD_TOKEN, default "not-a-token":
// the page must say the token is rejected), E2E_FINDINGS (auto: the findings layer is checked with
// whatever the gateway lists, and skipped, saying so, when it has no /v1/findings; require: at least
// 3 findings on the map must be listed, as the mock does). Exit 0 = pass, 1 = a check failed, 2 = bad usage.
// Prints "landmark-id: <id>" for the landmark it adds and "ok" last.
import { Failure, landmarksTagged, launch, rest, roadPoint, step, text, waitFor, withToken } from './e2e_lib.mjs';
import { findingsAsOperator, findingsHiddenFromRider } from './e2e_findings.mjs';

const env = process.env;
const MODE = env.E2E_MODE || 'full';
const URL_ = env.DASHBOARD_URL;
const SCREENSHOT = env.SCREENSHOT || 'dashboard-e2e.png';
const GOAL_TEXT = env.GOAL_TEXT || 'take me somewhere I can sit';
const TIMEOUT_S = Number(env.TIMEOUT_S || 300);
const EXPECT_ARRIVED = (env.EXPECT_ARRIVED ?? '1') !== '0';
const FINDINGS = env.E2E_FINDINGS || 'auto';
const LOAD_S = 60;
const TAG = 'e2e fountain';
// A tag as a hostile writer would store it: shown as text, it must never run (stored XSS).
const HOSTILE_TAG = '<img src=x onerror=__xssRan=1>';

function usage(problem) {
  console.error(`e2e: ${problem}\nusage: DASHBOARD_URL=http://HOST:PORT/ RIDER_TOKEN=… OPERATOR_TOKEN=… `
    + 'SCREENSHOT=out.png [GOAL_TEXT=…] [TIMEOUT_S=300] [EXPECT_ARRIVED=1] [E2E_MODE=unreachable|bad-token] '
    + '[E2E_FINDINGS=auto|require] '
    + 'node test/e2e.mjs');
  process.exit(2);
}
if (!URL_) usage('DASHBOARD_URL is not set');
if (MODE === 'full' && (!env.RIDER_TOKEN || !env.OPERATOR_TOKEN)) usage('RIDER_TOKEN and OPERATOR_TOKEN are needed');
if (!['full', 'unreachable', 'bad-token'].includes(MODE)) usage(`unknown E2E_MODE "${MODE}" (full, unreachable, bad-token)`);
if (!['auto', 'require'].includes(FINDINGS)) usage(`unknown E2E_FINDINGS "${FINDINGS}" (auto, require)`);
if (!Number.isFinite(TIMEOUT_S) || TIMEOUT_S <= 0) usage(`TIMEOUT_S must be a positive number of seconds, not "${env.TIMEOUT_S}"`);

const shotBeside = (suffix) => SCREENSHOT.replace(/(\.png)?$/i, `-${suffix}.png`);

async function open(page, token) {
  try {
    await page.goto(withToken(URL_, token), { waitUntil: 'domcontentloaded', timeout: LOAD_S * 1000 });
  } catch (e) {
    throw new Failure(`cannot open ${URL_}: ${e.message.split('\n')[0]} (is the gateway serving the dashboard?)`);
  }
}

// The page has loaded the map: >= 10 road paths, >= 1 landmark marker, the token accepted.
async function mapLoaded(page) {
  await waitFor('the map to load (>= 10 .road paths and >= 1 landmark)', async () => {
    const roads = await page.locator('path.road').count();
    const landmarks = await page.locator('path.landmark').count();
    const auth = await text(page, 'auth');
    const message = await text(page, 'message');
    if (/rejected|expired/.test(auth)) return { fail: `the page says "${auth}"` };
    return { done: roads >= 10 && landmarks >= 1, roads, landmarks,
             detail: `${roads} roads, ${landmarks} landmarks, auth "${auth}", message "${message}"` };
  }, LOAD_S).then((r) => step(`map loaded: ${r.roads} roads, ${r.landmarks} landmarks`));
}

const vehicleStatus = (page, id) => page.evaluate((vid) => {
  const v = window.__dashboard.state.vehicles[vid];
  return v ? { status: v.status, seen: v.seen, missionId: v.missionId } : null;
}, id);

const poseOf = (status) => status?.estimate?.pose?.pose;

async function submitGoal(page) {
  await page.getByTestId('goal-text').fill(GOAL_TEXT);
  await page.getByTestId('goal-submit').click();
  let record = await waitFor(`the answer to the goal "${GOAL_TEXT}"`, async () => {
    const goal = await page.evaluate(() => window.__dashboard.state.lastGoal);
    const message = await text(page, 'message');
    if (/goal not accepted/.test(message)) return { fail: message };
    return { done: Boolean(goal), goal, detail: message };
  }, LOAD_S).then((r) => r.goal);
  if (record.state === 'GOAL_STATE_NEEDS_CHOICE') {
    step(`ambiguous (${record.resolution?.note}); choosing the first candidate`);
    await page.getByTestId('candidate').first().click();
    const first = record.id;
    record = await waitFor('the answer to the chosen candidate', async () => {
      const goal = await page.evaluate(() => window.__dashboard.state.lastGoal);
      const message = await text(page, 'message');
      if (/goal not accepted/.test(message)) return { fail: message };
      return { done: goal && goal.id !== first, goal, detail: message };
    }, LOAD_S).then((r) => r.goal);
  }
  const resolution = record.resolution ?? {};
  const tag = resolution.landmark?.landmark?.tag;
  const shownDescription = await text(page, 'resolution-description');
  const shownLandmark = await text(page, 'resolution-landmark');
  if (!resolution.description || shownDescription !== resolution.description) {
    throw new Failure(`the page shows description "${shownDescription}", the gateway said "${resolution.description}"`);
  }
  if (!tag || !shownLandmark.includes(tag)) {
    throw new Failure(`the page shows landmark "${shownLandmark}", the gateway chose "${tag ?? '(none)'}"`);
  }
  if (record.state !== 'GOAL_STATE_SUBMITTED' || !record.missionId) {
    throw new Failure(`the goal was not submitted (state ${record.state}, mission "${record.missionId}")`);
  }
  step(`goal "${GOAL_TEXT}" -> "${resolution.description}" -> ${tag} (${resolution.backend}), mission ${record.missionId}`);
  return record;
}

// A page opened in the middle of the mission: the gateway's history gives it the track so far
// and plots with every tick, not only what arrives after the page loaded.
async function openedLate(page, record, reopen) {
  await reopen();
  const loaded = await waitFor('the mission history in a page opened late', async () => {
    const h = await page.evaluate(() => window.__dashboard.state.history);
    return { done: h && h.missionId === record.missionId && h.samples >= 30 && h.track >= 5, h,
             detail: JSON.stringify(h) };
  }, 20);
  const plotted = await page.evaluate(() => window.__dashboard.plots.uncertainty.data[0].length);
  const vertices = await page.evaluate((id) => {
    const d = document.querySelector('path.track')?.getAttribute('d') ?? '';
    const drawn = (d.match(/[ML]/g) ?? []).length;  // Leaflet simplifies by zoom: at least a segment
    return drawn >= 2 ? window.__dashboard.fleet.entries.get(id)?.layer.trackPoints.length ?? 0 : 0;
  }, record.vehicleId || 'car-1');
  if (plotted < loaded.h.samples * 0.9) {
    throw new Failure(`the uncertainty plot has ${plotted} points; the history had ${loaded.h.samples}`);
  }
  if (vertices < 5) throw new Failure(`the track on the map has ${vertices} points`);
  step(`opened late: ${loaded.h.samples} samples and a track of ${loaded.h.track} points from the history `
    + `(${plotted} points plotted, ${vertices} on the map)`);
}

async function drive(page, record, reopen) {
  const vehicleId = record.vehicleId || await page.evaluate(() => window.__dashboard.state.selected);
  const deadline = Date.now() + TIMEOUT_S * 1000;
  const left = () => Math.max(1, (deadline - Date.now()) / 1000);
  const probe = (wanted, extra) => async () => {
    const v = await vehicleStatus(page, vehicleId);
    const shown = await text(page, 'mission-state');
    const status = v?.status;
    if (!status || status.missionId !== record.missionId) return { detail: `mission "${status?.missionId}" in the stream` };
    const state = status.state.replace('MISSION_STATE_', '');
    if ((state === 'FAILED' || state === 'CANCELLED') && (EXPECT_ARRIVED || wanted === 'DRIVING')) {
      return { fail: `mission ${record.missionId} ${state}: ${status.reason || 'no reason given'}` };
    }
    // The panel redraws at 10 Hz: a fast mission may show the next state already.
    const reached = v.seen.includes(`MISSION_STATE_${wanted}`) && (shown === wanted || shown === 'ARRIVED');
    return { done: reached && (!extra || extra(status)), status, detail: `${shown}, ${status.reason || ''}` };
  };
  const driving = await waitFor('mission-state DRIVING', probe('DRIVING'), left());
  const start = poseOf(driving.status);
  step(`DRIVING from (${start.x.toFixed(1)}, ${start.y.toFixed(1)})`);
  const moved = (s) => poseOf(s) && Math.hypot(poseOf(s).x - start.x, poseOf(s).y - start.y) > 5;
  const far = await waitFor('the estimate to move > 5 m', probe('DRIVING', moved), left());
  step(`moved to (${poseOf(far.status).x.toFixed(1)}, ${poseOf(far.status).y.toFixed(1)})`);
  if (await page.locator('.vehicle-estimate').count() < 1) throw new Failure('no .vehicle-estimate marker on the map');
  if (far.status.hasTruth && await page.locator('.vehicle-truth').count() < 1) {
    throw new Failure('the stream has the truth but no .vehicle-truth marker is drawn');
  }
  if (reopen) {
    const along = (s) => Number(s.distanceM) > 50;
    await waitFor('50 m driven before opening the page again', probe('DRIVING', along), left());
    await openedLate(page, record, reopen);
  }
  if (!EXPECT_ARRIVED) return;
  const arrived = await waitFor(`mission-state ARRIVED within ${TIMEOUT_S} s`, probe('ARRIVED', (s) => s.state.endsWith('ARRIVED')), left());
  await waitFor('the panel to show ARRIVED', async () => ({ done: (await text(page, 'mission-state')) === 'ARRIVED' }), 5);
  const points = await page.evaluate(() => window.__dashboard.plots.uncertainty.data[0].length);
  if (points < 2) throw new Failure(`the uncertainty plot has ${points} point(s) after the drive`);
  step(`ARRIVED after ${Number(arrived.status.distanceM).toFixed(0)} m; the uncertainty plot has ${points} points`);
}

// A second mission is started (through the REST API, as an app would); the first is now a past
// mission: the select lists it under its goal, and choosing it draws its track and whole plots.
async function pastMission(page, first) {
  const vehicleId = first.vehicleId || 'car-1';
  const res = await fetch(new URL('/v1/goals', URL_), {
    method: 'POST', headers: { Authorization: `Bearer ${env.OPERATOR_TOKEN}`, 'Content-Type': 'application/json' },
    body: JSON.stringify({ text: GOAL_TEXT, vehicleId, acceptAmbiguous: true }),
  });
  const body = await res.text();
  if (!res.ok) throw new Failure(`POST /v1/goals for a second mission answered ${res.status}: ${body.slice(0, 300)}`);
  const second = JSON.parse(body);
  if (!second.missionId) throw new Failure(`the second goal started no mission: ${body.slice(0, 300)}`);
  await waitFor('the page to follow the second mission', async () => {
    const v = await vehicleStatus(page, vehicleId);
    return { done: v?.missionId === second.missionId, detail: `mission "${v?.missionId}"` };
  }, 30);
  const option = await waitFor('the first mission in the mission select', async () => {
    const options = await page.getByTestId('mission-select').evaluate((select) => [...select.options]
      .map((o) => ({ value: o.value, label: o.textContent, disabled: o.disabled })));
    const o = options.find((x) => x.value === first.missionId);
    return { done: Boolean(o) && !o.disabled, o, detail: JSON.stringify(options) };
  }, 20).then((r) => r.o);
  const description = first.resolution?.description;
  if (description && !option.label.includes(description)) {
    throw new Failure(`the past mission is listed as "${option.label}", not by its goal "${description}"`);
  }
  await page.getByTestId('mission-select').selectOption(first.missionId);
  const loaded = await waitFor('the past mission in the plots', async () => {
    const h = await page.evaluate(() => window.__dashboard.state.history);
    return { done: h?.past === first.missionId && h.missionId === first.missionId && h.samples >= 30 && h.track >= 5,
             h, detail: JSON.stringify(h) };
  }, 20);
  const plotted = await page.evaluate(() => window.__dashboard.plots.uncertainty.data[0].length);
  const points = await page.evaluate((id) => window.__dashboard.fleet.entries.get(id)?.layer.trackPoints.length ?? 0,
                                     vehicleId);
  if (plotted < loaded.h.samples * 0.9) {
    throw new Failure(`the past mission's plot has ${plotted} points; its history had ${loaded.h.samples}`);
  }
  if (points < 5) throw new Failure(`the past mission's track on the map has ${points} points`);
  step(`past mission "${option.label}": ${loaded.h.samples} samples (${plotted} plotted), a track of ${points} points`);
  await page.getByTestId('mission-select').selectOption('');
  await waitFor('the current mission shown again', async () => {
    const h = await page.evaluate(() => window.__dashboard.state.history);
    return { done: h?.past === null && h.missionId === second.missionId, detail: JSON.stringify(h) };
  }, 20);
}

// Annotate mode, a click on a road's midpoint, the tag typed and saved; the message it shows.
async function annotate(page, skip, tag = TAG) {
  if ((await page.getByTestId('annotate').getAttribute('aria-pressed')) !== 'true') await page.getByTestId('annotate').click();
  const point = await roadPoint(page, skip);
  const box = await page.getByTestId('map').boundingBox();
  await page.mouse.click(box.x + point.px, box.y + point.py);
  await page.getByTestId('tag-input').waitFor({ state: 'visible', timeout: 10000 });
  await page.getByTestId('tag-input').fill(tag);
  const before = await text(page, 'message');
  await page.getByTestId('tag-save').click();
  const shown = await waitFor('a message after saving', async () => {
    const m = await text(page, 'message');
    return { done: m && m !== before && !/^saving/.test(m), m };
  }, 20);
  return { point, message: shown.m };
}

async function full() {
  const { page, problems, close } = await launch(env.CHROMIUM || '/usr/bin/chromium');
  try {
    await open(page, env.OPERATOR_TOKEN);
    await mapLoaded(page);
    const record = await submitGoal(page);
    await drive(page, record, async () => {
      await open(page, env.OPERATOR_TOKEN);
      await mapLoaded(page);
    });
    await page.screenshot({ path: shotBeside('arrived') });
    if (EXPECT_ARRIVED) await pastMission(page, record);

    const before = await landmarksTagged(URL_, env.OPERATOR_TOKEN, TAG);
    const { point, message } = await annotate(page, 0);
    if (!/saved landmark/.test(message)) throw new Failure(`saving "${TAG}" as the operator: the page says "${message}"`);
    const after = await landmarksTagged(URL_, env.OPERATOR_TOKEN, TAG);
    const added = after.filter((l) => !before.some((b) => b.id === l.id));
    if (added.length !== 1) throw new Failure(`expected 1 new "${TAG}" in GET /v1/landmarks, found ${added.length}`);
    const at = added[0].positionMap ?? {};
    const off = Math.hypot(at.x - point.x, at.y - point.y);
    if (!(off < 3)) throw new Failure(`"${TAG}" is at (${at.x}, ${at.y}), ${off.toFixed(1)} m from the click at (${point.x}, ${point.y})`);
    await waitFor(`the "${TAG}" marker`, async () => ({ done: await page.locator(`path.landmark[data-tag="${TAG}"]`).count() >= 1 }), 10);
    console.log(`landmark-id: ${added[0].id}`);
    const findings = { url: URL_, operatorToken: env.OPERATOR_TOKEN, riderToken: env.RIDER_TOKEN, mode: FINDINGS,
                       screenshot: shotBeside };
    const audited = await findingsAsOperator(page, findings);

    await open(page, env.RIDER_TOKEN);
    await mapLoaded(page);
    if (audited) await findingsHiddenFromRider(page, findings);
    const denied = await annotate(page, 1);
    if (!/operator role needed/.test(denied.message)) throw new Failure(`a rider saving a landmark: the page says "${denied.message}"`);
    const still = await landmarksTagged(URL_, env.OPERATOR_TOKEN, TAG);
    if (still.length !== after.length) throw new Failure(`the rider's "${TAG}" was stored (${still.length} now, ${after.length} before)`);
    step(`rider refused: "${denied.message}"`);
    await hostileTagIsText(page);
    const uncaught = problems.filter((p) => p.startsWith('uncaught'));
    if (uncaught.length) throw new Failure(`the page threw: ${uncaught.join('; ')}`);
    await page.waitForTimeout(300);  // Leaflet fades a popup in over 0.2 s
    await page.screenshot({ path: SCREENSHOT });
  } catch (e) {
    await page.screenshot({ path: SCREENSHOT }).catch(() => {});
    if (problems.length) console.error(`page console:\n  ${problems.slice(-15).join('\n  ')}`);
    throw e;
  } finally {
    await close();
  }
}

// The operator stores a tag that is HTML; the rider hovers its marker: the tooltip shows the text,
// holds no element made from it, and nothing ran.
async function hostileTagIsText(page) {
  const { x, y } = await roadPoint(page, 2);
  const saved = await createLandmark(env.OPERATOR_TOKEN, HOSTILE_TAG, x, y);
  await open(page, env.RIDER_TOKEN);
  await mapLoaded(page);
  const marker = page.locator(`path.landmark[data-id="${saved.id}"]`);
  await waitFor('the hostile-tag marker', async () => ({ done: await marker.count() === 1 }), 10);
  // Centered, and the pointer event sent to the marker itself: on a crowded map the car or
  // another marker may sit on top of it.
  await page.evaluate((id) => {
    const { map, mapView } = window.__dashboard;
    map.setView(mapView.markers.get(id).getLatLng(), map.getZoom(), { animate: false });
  }, saved.id);
  await marker.dispatchEvent('mouseover');
  const shown = await waitFor('its tooltip', async () => {
    const tip = await page.evaluate(() => [...document.querySelectorAll('.leaflet-tooltip')]
      .map((t) => ({ text: t.textContent, elements: t.querySelectorAll('img, script, [onerror]').length })));
    if (tip.some((t) => t.elements > 0)) return { fail: `the tag became HTML: ${JSON.stringify(tip)}` };
    return { done: tip.some((t) => t.text === HOSTILE_TAG), tip, detail: JSON.stringify(tip) };
  }, 10);
  const ran = await page.evaluate(() => window.__xssRan);
  const elements = shown.tip.reduce((n, t) => n + t.elements, 0);
  if (ran !== undefined || elements > 0) {
    throw new Failure(`the tag "${HOSTILE_TAG}" became HTML in the tooltip (${elements} element(s), ran: ${ran})`);
  }
  step(`the tag "${HOSTILE_TAG}" is shown to the rider as text`);
}

// A landmark created through the gateway's REST API (operator role); its JSON answer.
async function createLandmark(token, tag, x, y) {
  const res = await fetch(new URL('/v1/landmarks', URL_), {
    method: 'POST', headers: { Authorization: `Bearer ${token}`, 'Content-Type': 'application/json' },
    body: JSON.stringify({ tag, positionMap: { x, y } }),
  });
  const body = await res.text();
  if (!res.ok) throw new Failure(`POST /v1/landmarks "${tag}" answered ${res.status}: ${body.slice(0, 300)}`);
  return JSON.parse(body);
}

// The page is opened while the gateway runs; after "page-loaded" on stdout the caller stops the
// gateway, and the page must say so (unreachable, retrying) and keep its controls.
async function unreachable() {
  const { page, close } = await launch(env.CHROMIUM || '/usr/bin/chromium');
  const controls = ['token', 'connection', 'map', 'goal-text', 'goal-submit', 'annotate', 'message'];
  try {
    await open(page, env.OPERATOR_TOKEN || env.RIDER_TOKEN || '');
    await waitFor('the page to connect', async () => ({ done: (await text(page, 'connection')) === 'connected' }), LOAD_S);
    console.log('page-loaded');
    const shown = await waitFor('the connection indicator to say unreachable/retrying', async () => {
      const c = await text(page, 'connection');
      return { done: /unreachable/.test(c) && /retrying in \d+ s/.test(c), c, detail: c };
    }, TIMEOUT_S);
    for (const id of controls) {
      if (!(await page.getByTestId(id).isVisible())) throw new Failure(`the "${id}" control is gone while the gateway is down`);
    }
    step(`the page says "${shown.c}" and keeps its controls`);
    await page.screenshot({ path: SCREENSHOT });
  } catch (e) {
    await page.screenshot({ path: SCREENSHOT }).catch(() => {});
    throw e;
  } finally {
    await close();
  }
}

// A token the gateway does not know: the page says so (with the gateway's message) and keeps its controls.
async function badToken() {
  const { page, close } = await launch(env.CHROMIUM || '/usr/bin/chromium');
  try {
    await open(page, env.BAD_TOKEN || 'not-a-token');
    const shown = await waitFor('the token to be rejected', async () => {
      const auth = await text(page, 'auth');
      return { done: /^token rejected\/expired: \S/.test(auth), auth, detail: auth };
    }, LOAD_S);
    for (const id of ['token', 'goal-text', 'annotate', 'map']) {
      if (!(await page.getByTestId(id).isVisible())) throw new Failure(`the "${id}" control is gone after a bad token`);
    }
    step(`the page says "${shown.auth}"`);
    await page.screenshot({ path: SCREENSHOT });
  } catch (e) {
    await page.screenshot({ path: SCREENSHOT }).catch(() => {});
    throw e;
  } finally {
    await close();
  }
}

try {
  await ({ full, unreachable, 'bad-token': badToken })[MODE]();
  console.log('ok');
} catch (e) {
  console.error(`FAIL: ${e instanceof Failure ? e.message : e.stack}`);
  console.error(`screenshot: ${SCREENSHOT}`);
  process.exit(1);
}
