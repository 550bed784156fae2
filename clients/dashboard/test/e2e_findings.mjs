// e2e.mjs's checks of the landmark-audit findings layer, against whatever the gateway lists (the
// mock lists one finding of each kind; a real town may list none):
//   operator: the panel and one marker per finding with a map position; each kind's evidence on
//     hover; the misplaced arrow; an accept (the marker goes, the landmark list reloads with the
//     change) and a reject (the marker goes, the landmarks stay); a finding decided elsewhere
//     meanwhile (the page says it was already decided); the gateway's 409 and 403;
//   rider: no panel, no marker, no error, and GET /v1/findings asked once, not again.
// Independent of src/: the expected words are derived from the gateway's JSON here.
import { Failure, call, step, text, waitFor } from './e2e_lib.mjs';

const KINDS = ['LIKELY_MISSING', 'LIKELY_MISPLACED', 'LIKELY_MISLABELED', 'CANDIDATE_NEW'];
const label = (kind) => kind.toLowerCase().replace('_', ' ');  // "likely missing", "candidate new"
const n = (v) => Number(v ?? 0);
const onMap = (f) => Number.isFinite(f.positionMap?.x) && Number.isFinite(f.positionMap?.y);
const markerOf = (page, id) => page.locator(`[data-testid="finding-marker"][data-id="${id}"]`);
const landmarkPath = (page, id) => page.locator(`path.landmark[data-id="${id}"]`);
const messageKind = (page) => page.getByTestId('message').getAttribute('data-kind');

// What a person must read in the finding's tooltip.
function expectedEvidence(f) {
  const words = [label(f.kind), `${Math.round(n(f.confidence) * 100)}%`, `passes ${n(f.passes)}`, `seen ${n(f.seen)}`,
                 `drives ${n(f.drives)}`, `detections ${n(f.detections)}`];
  if (f.kind === 'CANDIDATE_NEW') words.push(f.proposedTag || f.tag);
  else words.push(f.tag);
  if (f.kind === 'LIKELY_MISLABELED') words.push(f.proposedTag);
  return words.filter(Boolean);
}

async function listed(ctx, token, query = '') {
  const r = await call(ctx.url, 'GET', `/findings${query}`, token);
  if (r.status !== 200) throw new Failure(`GET /v1/findings${query} answered ${r.status}: ${JSON.stringify(r.body).slice(0, 300)}`);
  return r.body.findings ?? [];
}

const decideRest = (ctx, token, id, verb) => call(ctx.url, 'POST', `/findings/${encodeURIComponent(id)}:${verb}`, token);

// Centers the finding's marker (the car or a landmark may sit on top of it elsewhere).
const center = (page, id) => page.evaluate((fid) => {
  const { map, audit } = window.__dashboard;
  map.setView(audit.layer.entries.get(fid).marker.getLatLng(), Math.max(map.getZoom(), 0), { animate: false });
}, id);

async function hover(page, f) {
  await center(page, f.id);
  await markerOf(page, f.id).dispatchEvent('mouseover');
  const words = expectedEvidence(f);
  const shown = await waitFor(`the evidence of ${f.id} on hover`, async () => {
    const tips = await page.evaluate(() => [...document.querySelectorAll('.leaflet-tooltip.finding-tooltip')]
      .map((t) => ({ text: t.innerText, elements: t.querySelectorAll('img, script, [onerror]').length })));
    const tip = tips.find((t) => t.text.includes(label(f.kind)));
    if (tip?.elements) return { fail: `the tooltip holds markup made from the finding: ${JSON.stringify(tip)}` };
    const missing = tip ? words.filter((w) => !tip.text.includes(w)) : words;
    return { done: tip && missing.length === 0, tip, detail: `${JSON.stringify(tips)}; missing ${JSON.stringify(missing)}` };
  }, 10);
  await markerOf(page, f.id).dispatchEvent('mouseout');
  return shown.tip.text.replace(/\s+/g, ' ').trim();
}

// A click on the marker of an open popup closes it (Leaflet toggles), and the closing popup stays in
// the page for its 0.2 s fade: an open one is left as it is.
async function openPopup(page, f) {
  const open = await page.evaluate((fid) => window.__dashboard.audit.layer.entries.get(fid)?.marker.isPopupOpen()
                                    ?? false, f.id);
  if (!open) {
    await center(page, f.id);
    await markerOf(page, f.id).dispatchEvent('click');
  }
  const popup = page.locator(`[data-testid="finding-popup"][data-id="${f.id}"]`);
  await popup.waitFor({ state: 'visible', timeout: 10000 });
  return popup;
}

// Clicks Accept or Reject in the finding's popup; the message the page then shows.
async function decideInPage(page, f, verb, expect) {
  const popup = await openPopup(page, f);
  await popup.getByTestId(`finding-${verb}`).click();
  const shown = await waitFor(`the page to say the ${f.kind} finding was ${verb}ed`, async () => {
    const m = await text(page, 'message');
    if (/operator role needed|was not (accepted|rejected)/.test(m)) return { fail: m };
    return { done: expect.test(m) && await markerOf(page, f.id).count() === 0, m, detail: m };
  }, 20);
  return shown.m;
}

// A probe that is done when the page's landmarks show what accepting `f` changed.
function acceptedInPage(page, f, before) {
  return async () => {
    const landmarks = await page.evaluate(() => window.__dashboard.state.landmarks);
    const mine = landmarks.find((l) => l.id === f.landmarkId);
    const near = (p, q, m) => p && q && Math.hypot(p.x - q.x, p.y - q.y) < m;
    switch (f.kind) {
      case 'LIKELY_MISSING':
        return { done: !mine && await landmarkPath(page, f.landmarkId).count() === 0, detail: `${f.landmarkId} still listed` };
      case 'LIKELY_MISLABELED':
        return { done: mine?.tag === f.proposedTag
                   && await landmarkPath(page, f.landmarkId).getAttribute('data-tag') === f.proposedTag,
                 detail: `${f.landmarkId} is "${mine?.tag}"` };
      case 'LIKELY_MISPLACED':
        return { done: near(mine?.positionMap, f.proposedPositionMap, 1), detail: JSON.stringify(mine?.positionMap) };
      default: {
        const added = landmarks.filter((l) => !before.some((b) => b.id === l.id) && l.tag === f.proposedTag
                                          && near(l.positionMap, f.proposedPositionMap, 1));
        return { done: added.length === 1 && await landmarkPath(page, added[0].id).count() === 1,
                 detail: `${added.length} new "${f.proposedTag}"` };
      }
    }
  };
}

const first = (list, order, except = []) => order.map((k) => list.find((f) => f.kind === k && !except.includes(f)))
  .find(Boolean);

// ctx: {url, operatorToken, riderToken, mode ('auto' | 'require'), screenshot(path suffix)}.
// The page shows the dashboard as the operator. False when the gateway has no findings route.
export async function findingsAsOperator(page, ctx) {
  const probe = await call(ctx.url, 'GET', '/findings', ctx.operatorToken);
  if (probe.status === 404 && ctx.mode !== 'require') {
    step('the gateway has no GET /v1/findings: the findings layer is not checked');
    return false;
  }
  const all = await listed(ctx, ctx.operatorToken);
  const drawn = all.filter(onMap);
  if (ctx.mode === 'require' && drawn.length < 3) {
    throw new Failure(`E2E_FINDINGS=require: the gateway lists ${drawn.length} finding(s) with a map position, 3 needed`);
  }
  await waitFor('the findings panel and one marker per finding', async () => {
    const visible = await page.getByTestId('findings-panel').isVisible();
    const count = await text(page, 'findings-count');
    const markers = await page.locator('[data-testid="finding-marker"]').count();
    return { done: visible && markers === drawn.length && count.startsWith(`(${all.length}`),
             detail: `panel ${visible ? 'shown' : 'hidden'}, count "${count}", ${markers} markers` };
  }, 20);
  step(`findings: ${all.length} listed, ${drawn.length} on the map (${KINDS.map((k) => `${label(k)} `
    + `${all.filter((f) => f.kind === k).length}`).join(', ')})`);

  for (const kind of KINDS) {
    const f = drawn.find((x) => x.kind === kind);
    if (!f) continue;
    const tip = await hover(page, f);
    step(`hover ${f.id}: "${tip}"`);
    if (kind === 'LIKELY_MISPLACED' && await page.locator(`path.finding-move[data-id="${f.id}"]`).count() !== 1) {
      throw new Failure(`no arrow from ${f.id}'s position to its proposed position`);
    }
  }
  if (!drawn.length) return true;

  const target = first(drawn, ['LIKELY_MISSING', 'LIKELY_MISLABELED', 'CANDIDATE_NEW', 'LIKELY_MISPLACED']);
  const before = await page.evaluate(() => window.__dashboard.state.landmarks);
  await openPopup(page, target);
  await page.waitForTimeout(300);  // Leaflet fades a popup in over 0.2 s
  await page.screenshot({ path: ctx.screenshot('findings') });
  const accepted = await decideInPage(page, target, 'accept', /^accepted /);
  await waitFor(`the landmark list to show the accepted ${target.kind} finding`, acceptedInPage(page, target, before), 20);
  const resolved = await listed(ctx, ctx.operatorToken, '?include_resolved=true');
  const record = resolved.find((f) => f.id === target.id);
  if (record?.status !== 'ACCEPTED' || !record.resolvedBy) {
    throw new Failure(`${target.id} after the accept: ${JSON.stringify(record)}`);
  }
  step(`accepted ${target.id}: "${accepted}"; the landmark list reloaded with the change`);

  const other = first(drawn, ['LIKELY_MISLABELED', 'LIKELY_MISPLACED', 'CANDIDATE_NEW', 'LIKELY_MISSING'], [target]);
  if (!other) return true;
  const landmarkBefore = (await page.evaluate(() => window.__dashboard.state.landmarks)).find((l) => l.id === other.landmarkId);
  const rejected = await decideInPage(page, other, 'reject', /^rejected /);
  const landmarkAfter = (await page.evaluate(() => window.__dashboard.state.landmarks)).find((l) => l.id === other.landmarkId);
  if (JSON.stringify(landmarkBefore) !== JSON.stringify(landmarkAfter)) {
    throw new Failure(`rejecting ${other.id} changed its landmark: ${JSON.stringify(landmarkBefore)} -> ${JSON.stringify(landmarkAfter)}`);
  }
  const again = await decideRest(ctx, ctx.operatorToken, other.id, 'accept');
  if (again.status !== 409) throw new Failure(`accepting the rejected ${other.id} answered ${again.status}, not 409`);
  step(`rejected ${other.id}: "${rejected}"; deciding it again: 409 (${again.body?.error?.message})`);

  const third = first(drawn, ['CANDIDATE_NEW', 'LIKELY_MISSING', 'LIKELY_MISLABELED', 'LIKELY_MISPLACED'], [target, other]);
  if (third) {
    const popup = await openPopup(page, third);
    const elsewhere = await decideRest(ctx, ctx.operatorToken, third.id, 'reject');
    if (elsewhere.status !== 200) throw new Failure(`rejecting ${third.id} through the API answered ${elsewhere.status}`);
    await popup.getByTestId('finding-accept').click();
    const shown = await waitFor('the page to say the finding was already decided', async () => {
      const m = await text(page, 'message');
      return { done: /already decided/.test(m) && await markerOf(page, third.id).count() === 0, m, detail: m };
    }, 20);
    step(`${third.id}, decided elsewhere meanwhile: "${shown.m}"`);
  }
  const open = (await listed(ctx, ctx.operatorToken)).length;
  await waitFor(`the count to say (${open})`, async () => {
    const count = await text(page, 'findings-count');
    return { done: count.startsWith(`(${open}`), detail: count };
  }, 20);
  const still = (await listed(ctx, ctx.operatorToken)).find(onMap);
  if (still) {
    const denied = await decideRest(ctx, ctx.riderToken, still.id, 'accept');
    if (denied.status !== 403) throw new Failure(`a rider accepting ${still.id} answered ${denied.status}, not 403`);
  }
  return true;
}

// The page shows the dashboard as the rider, just loaded.
export async function findingsHiddenFromRider(page, ctx) {
  const r = await call(ctx.url, 'GET', '/findings', ctx.riderToken);
  if (r.status !== 403 && r.status !== 404) throw new Failure(`a rider's GET /v1/findings answered ${r.status}, not 403`);
  const settled = await waitFor('the rider\'s findings to be refused, silently', async () => {
    const s = await page.evaluate(() => ({ ...window.__dashboard.state.findings }));
    return { done: ['denied', 'unavailable'].includes(s.status), s, detail: JSON.stringify(s) };
  }, 20);
  await page.waitForTimeout(2500);  // time for a retry that must not come
  const s = await page.evaluate(() => ({ ...window.__dashboard.state.findings }));
  if (s.requests !== 1) throw new Failure(`the rider's page asked for the findings ${s.requests} times`);
  if (await page.getByTestId('findings-panel').isVisible()) throw new Failure('the rider sees the findings panel');
  const markers = await page.locator('[data-testid="finding-marker"]').count();
  if (markers) throw new Failure(`the rider sees ${markers} finding marker(s)`);
  if (await messageKind(page) === 'error') throw new Failure(`the rider's page shows an error: "${await text(page, 'message')}"`);
  const auth = await text(page, 'auth');
  if (settled.s.status === 'denied' && !/rider/.test(auth)) throw new Failure(`the auth pill says "${auth}" after the 403`);
  step(`rider: no findings panel or marker, no error ("${await text(page, 'message')}"), asked once; "${auth}"`);
}
