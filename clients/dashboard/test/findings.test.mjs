// Unit tests of the findings helpers (no browser): reading protobuf JSON with defaults left out,
// each kind's mark, the evidence text, what an accept does, the list query and the decision path.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { FINDING_KINDS, acceptEffect, arrowHead, byConfidence, decisionMessage, decisionPath, evidenceLines,
         findingTag, findingsQuery, kindInfo, percent, proposedShiftM, readFinding } from '../src/findings.js';

const close = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);

const misplaced = readFinding({
  id: 'likely_misplaced:lm_7', kind: 'LIKELY_MISPLACED', landmarkId: 'lm_7', tag: 'atm', confidence: 0.936,
  passes: 5, seen: 5, drives: 3, detections: 9, positionSdM: 1.25, status: 'OPEN', appliedRevision: '0',
  position: { lat: 51.1, lon: 14.4 }, proposedPosition: { lat: 51.10005, lon: 14.4001 },
  positionMap: { x: 10, y: 20 }, proposedPositionMap: { x: 16, y: 28 },
});

test('a finding with its defaults left out reads as zeros, empty strings and OPEN', () => {
  const f = readFinding({ id: 'new:car-1/drive-3/2#0', kind: 'CANDIDATE_NEW', proposedTag: 'bench' });
  assert.equal(f.landmarkId, '');
  assert.equal(f.tag, '');
  assert.equal(f.confidence, 0);
  assert.equal(f.passes, 0);
  assert.equal(f.seen, 0);
  assert.equal(f.drives, 0);
  assert.equal(f.detections, 0);
  assert.equal(f.positionSdM, 0);
  assert.equal(f.status, 'OPEN');
  assert.equal(f.resolvedBy, '');
  assert.equal(f.appliedRevision, '0');
  assert.equal(f.positionMap, null);
  assert.equal(f.proposedPositionMap, null);
  assert.equal(readFinding(undefined).id, '');
});

test('positions are read only when both coordinates are numbers', () => {
  assert.deepEqual(readFinding({ positionMap: { x: 1.5, y: -2 } }).positionMap, { x: 1.5, y: -2 });
  assert.equal(readFinding({ positionMap: { x: 1 } }).positionMap, null);
  assert.deepEqual(readFinding({ positionMap: { x: 3, y: 0 } }).positionMap, { x: 3, y: 0 });
  assert.equal(readFinding({ appliedRevision: '42' }).appliedRevision, '42');
});

test('every kind has its own shape, letter and colour', () => {
  const kinds = Object.values(FINDING_KINDS);
  assert.equal(kinds.length, 4);
  for (const key of ['shape', 'letter', 'color', 'label', 'query']) {
    assert.equal(new Set(kinds.map((k) => k[key])).size, 4, `${key} is not distinct`);
  }
  assert.equal(kindInfo('LIKELY_MISSING').query, 'likely_missing');
  assert.equal(kindInfo('SOMETHING_NEW').letter, '?');
});

test('the evidence names the kind, confidence, tag and counts; a misplaced one how far', () => {
  const lines = evidenceLines(misplaced);
  assert.deepEqual(lines, ['likely misplaced · 94% confidence', '"atm"',
                           'passes 5 · seen 5 · drives 3 · detections 9', 'proposed 10.0 m away (sd 1.3 m)']);
  close(proposedShiftM(misplaced), 10);
});

test('a mislabeled finding shows both tags; a candidate its proposed tag', () => {
  const mislabeled = readFinding({ kind: 'LIKELY_MISLABELED', tag: 'park', proposedTag: 'playground', confidence: 0.92 });
  assert.equal(evidenceLines(mislabeled)[1], '"park" → "playground"');
  const candidate = readFinding({ kind: 'CANDIDATE_NEW', proposedTag: 'bike rack', drives: 3, detections: 6 });
  assert.equal(findingTag(candidate), 'bike rack');
  assert.equal(evidenceLines(candidate)[1], 'new "bike rack"');
  assert.equal(evidenceLines(candidate)[2], 'passes 0 · seen 0 · drives 3 · detections 6');
  assert.equal(evidenceLines(readFinding({ kind: 'LIKELY_MISSING' }))[1], '(no tag)');
});

test('confidence is shown as a whole percentage, clamped to 0-100', () => {
  assert.equal(percent(0.975), '98%');
  assert.equal(percent(1.2), '100%');
  assert.equal(percent(undefined), '0%');
});

test('what an accept changes, before and after', () => {
  const missing = readFinding({ kind: 'LIKELY_MISSING', landmarkId: 'node/1008', tag: 'post office' });
  assert.equal(acceptEffect(missing), 'deletes landmark "post office" (node/1008)');
  assert.equal(acceptEffect(missing, { done: true }), 'deleted landmark "post office" (node/1008)');
  assert.equal(acceptEffect(misplaced), 'moves landmark "atm" (lm_7) 10.0 m');
  const relabel = readFinding({ kind: 'LIKELY_MISLABELED', landmarkId: 'lm_1', tag: 'park', proposedTag: 'playground' });
  assert.equal(acceptEffect(relabel, { done: true }), 'retagged landmark lm_1 from "park" to "playground"');
  assert.equal(acceptEffect(readFinding({ kind: 'CANDIDATE_NEW', proposedTag: 'bench' })), 'adds a landmark "bench"');
});

test('the decision message names who decided and the revision of an accept', () => {
  const missing = readFinding({ kind: 'LIKELY_MISSING', landmarkId: 'node/1008', tag: 'post office' });
  assert.equal(decisionMessage(missing, { status: 'ACCEPTED', resolvedBy: 'alice', appliedRevision: '12' }, 'accept'),
               'accepted likely missing "post office" by alice: deleted landmark "post office" (node/1008) (revision 12)');
  assert.equal(decisionMessage(missing, { status: 'REJECTED' }, 'reject'),
               'rejected likely missing "post office": the landmarks are unchanged');
});

test('the most confident first, ties by id', () => {
  const list = [{ id: 'b', confidence: 0.9 }, { id: 'a', confidence: 0.9 }, { id: 'c', confidence: 0.99 }];
  assert.deepEqual(list.sort(byConfidence).map((f) => f.id), ['c', 'a', 'b']);
});

test('the list query: bbox as an array or a box, kinds by either name, include_resolved', () => {
  assert.deepEqual(findingsQuery(), {});
  assert.deepEqual(findingsQuery({ bbox: [51.1, 14.4, 51.2, 14.5], kinds: ['LIKELY_MISSING', 'candidate_new'],
                                   includeResolved: true }),
                   { bbox: '51.1,14.4,51.2,14.5', kinds: 'likely_missing,candidate_new', include_resolved: 'true' });
  assert.deepEqual(findingsQuery({ bbox: { min: { lat: 1, lon: 2 }, max: { lat: 3, lon: 4 } }, includeResolved: false }),
                   { bbox: '1,2,3,4', include_resolved: 'false' });
  assert.throws(() => findingsQuery({ bbox: [1, 2, 3] }), RangeError);
  assert.throws(() => findingsQuery({ bbox: { min: { lat: 1 } } }), RangeError);
});

test('a decision path percent-encodes the whole id', () => {
  assert.equal(decisionPath('new:car-1/drive-3/2#0', 'accept'), '/findings/new%3Acar-1%2Fdrive-3%2F2%230:accept');
  assert.equal(decisionPath('likely_missing:lm_0123', 'reject'), '/findings/likely_missing%3Alm_0123:reject');
});

test('the arrowhead sits at the tip, symmetric about the line, capped by its length', () => {
  const [left, tip, right] = arrowHead({ x: 0, y: 0 }, { x: 10, y: 0 }, 2);
  assert.deepEqual(tip, { x: 10, y: 0 });
  close(left.x, 8);
  close(right.x, 8);
  close(left.y, 1);
  close(right.y, -1);
  const short = arrowHead({ x: 0, y: 0 }, { x: 0, y: 1 }, 5);
  close(short[1].y - short[0].y, 0.4);  // 40 % of the 1 m line
  assert.equal(arrowHead({ x: 1, y: 1 }, { x: 1, y: 1 }), null);
});
