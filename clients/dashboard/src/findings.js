// The landmark audit's findings (GET /v1/findings, proto altpilot.v1.Finding) as the page shows
// them: reading the protobuf JSON, each kind's icon and words, the evidence a person weighs, the
// change an accept makes, and the list query. Pure: no DOM, no Leaflet (test/findings.test.mjs).

// One entry per FindingKind: the mark drawn (shape + letter, so it never rests on colour alone),
// its colour, and what accepting it does to the landmark store.
export const FINDING_KINDS = {
  LIKELY_MISSING: { label: 'likely missing', letter: 'X', shape: 'circle', color: '#c92a2a', query: 'likely_missing' },
  LIKELY_MISPLACED: { label: 'likely misplaced', letter: 'M', shape: 'diamond', color: '#e67700',
                      query: 'likely_misplaced' },
  LIKELY_MISLABELED: { label: 'likely mislabeled', letter: 'T', shape: 'square', color: '#7048e8',
                       query: 'likely_mislabeled' },
  CANDIDATE_NEW: { label: 'candidate new', letter: '+', shape: 'triangle', color: '#0ca678', query: 'candidate_new' },
};
const UNKNOWN_KIND = { label: 'finding', letter: '?', shape: 'circle', color: '#495057', query: '' };

export const kindInfo = (kind) => FINDING_KINDS[kind] ?? UNKNOWN_KIND;

const count = (v) => {
  const n = Number(v ?? 0);
  return Number.isFinite(n) ? n : 0;
};
const str = (v) => (v === undefined || v === null ? '' : String(v));
const point = (p, a, b) => (p && Number.isFinite(Number(p[a])) && Number.isFinite(Number(p[b]))
  ? { [a]: Number(p[a]), [b]: Number(p[b]) } : null);

// A Finding as protobuf JSON prints it (camelCase; a field at its default may be left out) with
// every field present: numbers 0, strings '', positions null when absent; appliedRevision (uint64)
// as a string; status OPEN when unset.
export function readFinding(raw) {
  const f = raw ?? {};
  return {
    id: str(f.id), kind: str(f.kind), landmarkId: str(f.landmarkId), tag: str(f.tag),
    position: point(f.position, 'lat', 'lon'), proposedPosition: point(f.proposedPosition, 'lat', 'lon'),
    proposedTag: str(f.proposedTag), confidence: count(f.confidence), passes: count(f.passes), seen: count(f.seen),
    drives: count(f.drives), detections: count(f.detections), positionSdM: count(f.positionSdM),
    status: str(f.status) || 'OPEN', resolvedBy: str(f.resolvedBy), appliedRevision: str(f.appliedRevision ?? '0') || '0',
    positionMap: point(f.positionMap, 'x', 'y'), proposedPositionMap: point(f.proposedPositionMap, 'x', 'y'),
  };
}

// The tag a person reads for the finding: a candidate's is the proposed one.
export const findingTag = (f) => (f.kind === 'CANDIDATE_NEW' ? f.proposedTag || f.tag : f.tag || f.proposedTag);

// Meters between the mapped and the proposed position (map frame); null without both.
export function proposedShiftM(f) {
  if (!f.positionMap || !f.proposedPositionMap) return null;
  return Math.hypot(f.proposedPositionMap.x - f.positionMap.x, f.proposedPositionMap.y - f.positionMap.y);
}

export const percent = (confidence) => `${Math.round(Math.min(1, Math.max(0, count(confidence))) * 100)}%`;

// The evidence as lines of text (tooltip, popup, list): the kind and confidence; the tag (with
// the proposed one); the counts; for a misplaced landmark how far it would move.
export function evidenceLines(f) {
  const info = kindInfo(f.kind);
  const tag = findingTag(f);
  let tagLine = tag ? `"${tag}"` : '(no tag)';
  if (f.kind === 'LIKELY_MISLABELED') tagLine = `"${f.tag}" → "${f.proposedTag}"`;
  if (f.kind === 'CANDIDATE_NEW') tagLine = `new "${tag}"`;
  const lines = [`${info.label} · ${percent(f.confidence)} confidence`, tagLine,
                 `passes ${f.passes} · seen ${f.seen} · drives ${f.drives} · detections ${f.detections}`];
  const shift = proposedShiftM(f);
  if (f.kind === 'LIKELY_MISPLACED' && shift !== null) {
    lines.push(`proposed ${shift.toFixed(1)} m away (sd ${f.positionSdM.toFixed(1)} m)`);
  }
  return lines;
}

// What accepting the finding does to the landmark store, as a sentence ("deletes landmark …");
// done = true for what it did ("deleted landmark …").
export function acceptEffect(f, { done = false } = {}) {
  const verb = (now, past) => (done ? past : now);
  const shift = proposedShiftM(f);
  switch (f.kind) {
    case 'LIKELY_MISSING': return `${verb('deletes', 'deleted')} landmark "${f.tag}" (${f.landmarkId})`;
    case 'LIKELY_MISPLACED':
      return `${verb('moves', 'moved')} landmark "${f.tag}" (${f.landmarkId})${shift === null ? '' : ` ${shift.toFixed(1)} m`}`;
    case 'LIKELY_MISLABELED':
      return `${verb('retags', 'retagged')} landmark ${f.landmarkId} from "${f.tag}" to "${f.proposedTag}"`;
    case 'CANDIDATE_NEW': return `${verb('adds', 'added')} a landmark "${findingTag(f)}"`;
    default: return `${verb('changes', 'changed')} the landmark store`;
  }
}

// The sentence after a decision: `decided` is the gateway's answer (the Finding as decided).
export function decisionMessage(f, decided, verb) {
  const d = readFinding(decided);
  const who = d.resolvedBy ? ` by ${d.resolvedBy}` : '';
  const what = `${kindInfo(f.kind).label} "${findingTag(f)}"`;
  if (verb !== 'accept') return `rejected ${what}${who}: the landmarks are unchanged`;
  const revision = d.appliedRevision !== '0' ? ` (revision ${d.appliedRevision})` : '';
  return `accepted ${what}${who}: ${acceptEffect(f, { done: true })}${revision}`;
}

// Most confident first, then by id (a stable order for the list).
export const byConfidence = (a, b) => b.confidence - a.confidence || (a.id < b.id ? -1 : a.id > b.id ? 1 : 0);

// GET /v1/findings's query parameters: bbox as [minLat, minLon, maxLat, maxLon] or
// {min: {lat, lon}, max: {lat, lon}}; kinds as FindingKind names or their lower-case query
// names; includeResolved true/false. Absent options are left out (the gateway's defaults:
// everywhere, every kind, open ones only).
export function findingsQuery({ bbox, kinds, includeResolved } = {}) {
  const query = {};
  if (bbox) {
    const b = Array.isArray(bbox) ? bbox : [bbox.min?.lat, bbox.min?.lon, bbox.max?.lat, bbox.max?.lon];
    if (b.length !== 4 || !b.every((v) => Number.isFinite(Number(v)))) {
      throw new RangeError('bbox is [min_lat, min_lon, max_lat, max_lon] in degrees');
    }
    query.bbox = b.map(Number).join(',');
  }
  if (kinds?.length) {
    query.kinds = kinds.map((k) => FINDING_KINDS[k]?.query ?? String(k).toLowerCase()).join(',');
  }
  if (includeResolved !== undefined) query.include_resolved = includeResolved ? 'true' : 'false';
  return query;
}

// The URL path of a decision: ids hold ':', '/' and '#', so the whole id is percent-encoded.
export const decisionPath = (id, verb) => `/findings/${encodeURIComponent(id)}:${verb}`;

// An arrowhead at `to` pointing away from `from` (map frame, meters): [left, tip, right], or
// null for a zero-length line. sizeM is capped at 40 % of the line's length.
export function arrowHead(from, to, sizeM = 3) {
  const dx = to.x - from.x;
  const dy = to.y - from.y;
  const length = Math.hypot(dx, dy);
  if (!(length > 0)) return null;
  const size = Math.min(sizeM, 0.4 * length);
  const ux = dx / length;
  const uy = dy / length;
  const back = { x: to.x - ux * size, y: to.y - uy * size };
  const half = size * 0.5;
  return [{ x: back.x - uy * half, y: back.y + ux * half }, { x: to.x, y: to.y }, { x: back.x + uy * half, y: back.y - ux * half }];
}
