// A stand-in for the C++ goal gateway, for developing and testing the dashboard alone: serves
// dist/ at / and fakes the REST API at /v1/ (bearer tokens with rider/operator roles, protobuf-JSON
// bodies and {"error": {...}} failures) and the vehicles' SSE status streams.
//   PORT=0 RIDER_TOKEN=rider-secret OPERATOR_TOKEN=operator-secret node test/mock_server.mjs
// prints "mock gateway on http://127.0.0.1:PORT/" once it listens. MOCK_FAIL_AFTER_S=N makes every
// mission FAIL N seconds after it starts. The landmark audit starts with one open finding of each
// kind (mock_world.mjs); deciding one applies it as the map service would.
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { dirname, extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { BBOX, MAX_SNAP_M, MockVehicle, describe, initialFindings, initialLandmarks, makeRoads, nearestRoadPoint,
         similarity, toLatLon } from './mock_world.mjs';

const DIST = join(dirname(fileURLToPath(import.meta.url)), '..', 'dist');
const TOKENS = { [process.env.RIDER_TOKEN ?? 'rider-secret']: 'rider',
                 [process.env.OPERATOR_TOKEN ?? 'operator-secret']: 'operator' };
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.png': 'image/png',
                '.map': 'application/json', '.svg': 'image/svg+xml' };
const CODES = { 400: 'INVALID_ARGUMENT', 401: 'UNAUTHENTICATED', 403: 'PERMISSION_DENIED', 404: 'NOT_FOUND',
                409: 'FAILED_PRECONDITION', 415: 'INVALID_ARGUMENT' };
const NAMES = { operator: 'mock-operator', rider: 'mock-rider' };  // the tokens' names (resolvedBy)

const roads = makeRoads();
let landmarks = initialLandmarks();
let revision = landmarks.length;
const findings = initialFindings(landmarks);
let userIds = 0;
let auditIds = 0;
let goalIds = 0;
const failAfterS = Number(process.env.MOCK_FAIL_AFTER_S || Infinity);
const vehicles = new Map([['car-1', new MockVehicle('car-1', { x: -200, y: -150 }, { failAfterS })],
                          ['car-2', new MockVehicle('car-2', { x: 200, y: 150 }, { failAfterS })]]);
const watchers = new Map([...vehicles.keys()].map((id) => [id, new Set()]));

class HttpError extends Error {
  constructor(code, message) { super(message); this.code = code; }
}

function send(res, code, body) {
  res.writeHead(code, { 'Content-Type': 'application/json', 'Cache-Control': 'no-store' });
  res.end(`${JSON.stringify(body)}\n`);
}

function role(req, url) {
  const header = req.headers.authorization ?? '';
  const token = header.startsWith('Bearer ') ? header.slice(7) : url.searchParams.get('access_token') ?? '';
  const r = TOKENS[token];
  if (!r) throw new HttpError(401, token ? 'the token is unknown or expired' : 'missing bearer token (Authorization: Bearer <token>)');
  return r;
}

const needOperator = (r) => {
  if (r !== 'operator') throw new HttpError(403, 'this call needs the operator role; the token is a rider\'s');
};

async function body(req, allowed) {
  if (req.headers['content-type'] && !req.headers['content-type'].includes('application/json')) {
    throw new HttpError(415, `send JSON (Content-Type: application/json), not ${req.headers['content-type']}`);
  }
  let text = '';
  for await (const chunk of req) text += chunk;
  let value;
  try {
    value = text ? JSON.parse(text) : {};
  } catch (e) {
    throw new HttpError(400, `the body is not valid JSON: ${e.message}`);
  }
  const unknown = Object.keys(value).filter((k) => !allowed.includes(k));
  if (unknown.length) throw new HttpError(400, `the body is not a valid message: unknown field "${unknown[0]}"`);
  return value;
}

function checkTag(tag) {
  const t = String(tag ?? '').trim();
  if (!t || t.length > 64 || t.split(/\s+/).length > 3) {
    throw new HttpError(400, `a tag is 1-3 words and at most 64 characters, got "${t}"`);
  }
  return t;
}

function ranked(description) {
  return landmarks.map((landmark) => ({ landmark, score: similarity(description, landmark.tag), routeM: -1 }))
    .sort((a, b) => b.score - a.score);
}

function resolve(request) {
  const onRoad = (p) => {
    const near = nearestRoadPoint(roads, p);
    if (near.distance > MAX_SNAP_M) {
      throw new HttpError(400, `the goal is ${Math.round(near.distance)} m from the nearest road (at most ${MAX_SNAP_M} m); `
        + 'choose a point on or next to a road');
    }
    return { goalXy: p, goalOnRoad: near.point, goalLatlon: toLatLon(p), goalSnapM: near.distance };
  };
  const empty = { description: '', backend: '', rule: '', candidates: [], ambiguous: false, note: '' };
  if (request.landmarkId) {
    const landmark = landmarks.find((l) => l.id === request.landmarkId);
    if (!landmark) throw new HttpError(404, `no landmark "${request.landmarkId}"`);
    return { ...empty, description: landmark.tag, backend: 'landmark', landmark: { landmark, score: 1, routeM: -1 },
             candidates: [{ landmark, score: 1, routeM: -1 }], note: `going to the chosen ${landmark.tag}`,
             ...onRoad(landmark.positionMap) };
  }
  if (request.x !== undefined || request.y !== undefined) {
    if (!Number.isFinite(request.x) || !Number.isFinite(request.y)) throw new HttpError(400, 'x and y go together, in meters');
    return { ...empty, backend: 'xy', note: 'a point on the map', ...onRoad({ x: request.x, y: request.y }) };
  }
  if (!request.text || !String(request.text).trim()) throw new HttpError(400, 'give one of text, lat+lon, x+y or landmark_id');
  const { description, rule } = describe(String(request.text));
  const candidates = ranked(description).slice(0, 3);
  if (candidates[0].score < 0.3) throw new HttpError(400, `nothing on the map matches "${description}"`);
  const ambiguous = candidates.length > 1 && candidates[0].score - candidates[1].score < 0.05;
  const best = candidates[0];
  return { description, backend: 'offline', rule, landmark: best, candidates, ambiguous,
           note: ambiguous ? `"${best.landmark.tag}" and "${candidates[1].landmark.tag}" fit "${description}" about equally; choose one`
             : `the ${best.landmark.tag} fits "${description}" best`, ...onRoad(best.landmark.positionMap) };
}

const FINDING_KINDS = ['likely_missing', 'likely_misplaced', 'likely_mislabeled', 'candidate_new'];

// An open finding is about a landmark that is still there (as the map service computes them).
const current = (f) => f.kind === 'CANDIDATE_NEW' || landmarks.some((l) => l.id === f.landmarkId);

// GET /v1/findings: bbox (min_lat,min_lon,max_lat,max_lon), kinds (comma list), include_resolved.
function listFindings(params) {
  let box = null;
  if (params.has('bbox')) {
    const v = params.get('bbox').split(',').map(Number);
    if (v.length !== 4 || !v.every(Number.isFinite)) {
      throw new HttpError(400, `bbox must be min_lat,min_lon,max_lat,max_lon in degrees, got '${params.get('bbox')}'`);
    }
    box = v;
  }
  const kinds = params.has('kinds') ? params.get('kinds').split(',') : [];
  const unknown = kinds.find((k) => !FINDING_KINDS.includes(k.toLowerCase()));
  if (unknown !== undefined) throw new HttpError(400, `kinds: '${unknown}' is not one of ${FINDING_KINDS.join(', ')}`);
  const resolved = params.get('include_resolved');
  if (resolved !== null && resolved !== 'true' && resolved !== 'false') {
    throw new HttpError(400, 'include_resolved must be true or false');
  }
  const inBox = (p) => !box || (p && p.lat >= box[0] && p.lon >= box[1] && p.lat <= box[2] && p.lon <= box[3]);
  return findings.filter((f) => (f.status === 'OPEN' ? current(f) : resolved === 'true')
    && (!kinds.length || kinds.some((k) => k.toUpperCase() === f.kind))
    && (inBox(f.position) || inBox(f.proposedPosition)));
}

// POST /v1/findings/{id}:accept|:reject, as the map service's ResolveFinding: an accept changes
// the landmarks (source AUDIT); the finding as decided.
function decide(id, verb, by) {
  const f = findings.find((x) => x.id === id);
  if (!f || (f.status === 'OPEN' && !current(f))) throw new HttpError(404, `no finding '${id}'`);
  if (f.status !== 'OPEN') throw new HttpError(409, `finding '${id}' was ${f.status.toLowerCase()} by ${f.resolvedBy}`);
  if (verb === 'accept') {
    const landmark = landmarks.find((l) => l.id === f.landmarkId);
    if (f.kind === 'LIKELY_MISSING') landmarks = landmarks.filter((l) => l !== landmark);
    else if (f.kind === 'CANDIDATE_NEW') {
      landmarks.push({ id: `audit-${++auditIds}`, position: f.proposedPosition, positionMap: { ...f.proposedPositionMap },
                       tag: f.proposedTag, source: 'LANDMARK_SOURCE_AUDIT', osmRef: '', revision: String(revision + 1) });
    } else {
      if (f.kind === 'LIKELY_MISPLACED') {
        landmark.position = f.proposedPosition;
        landmark.positionMap = { ...f.proposedPositionMap };
      }
      if (f.kind === 'LIKELY_MISLABELED') landmark.tag = f.proposedTag;
      landmark.source = 'LANDMARK_SOURCE_AUDIT';
      landmark.revision = String(revision + 1);
    }
    f.appliedRevision = String(++revision);
  }
  f.status = verb === 'accept' ? 'ACCEPTED' : 'REJECTED';
  f.resolvedBy = by;
  return f;
}

function vehicleOf(id) {
  const vehicle = vehicles.get(id || 'car-1');
  if (!vehicle) throw new HttpError(404, `no vehicle "${id}" (known: ${[...vehicles.keys()].join(', ')})`);
  return vehicle;
}

function submit(request) {
  const vehicle = vehicleOf(request.vehicleId);
  const resolution = resolve(request);
  const record = { id: `goal-${++goalIds}`, vehicleId: vehicle.id, missionId: '', request, resolution,
                   created: new Date().toISOString(), missionError: '' };
  if (resolution.ambiguous && !request.acceptAmbiguous) return { ...record, state: 'GOAL_STATE_NEEDS_CHOICE' };
  record.missionId = vehicle.start(resolution.goalOnRoad, resolution.description, resolution.landmark?.landmark?.id ?? '',
                                   record.id);
  return { ...record, state: 'GOAL_STATE_SUBMITTED', mission: vehicle.status({ particles: false }) };
}

const GOAL_FIELDS = ['text', 'lat', 'lon', 'x', 'y', 'vehicleId', 'fromLat', 'fromLon', 'landmarkId', 'acceptAmbiguous', 'options'];

async function api(req, res, url) {
  const path = url.pathname;
  const m = req.method;
  if (m === 'GET' && path === '/v1/healthz') return send(res, 200, { status: 'SERVING' });
  const r = role(req, url);
  const history = path.match(/^\/v1\/vehicles\/([^/]+)\/history$/);
  if (m === 'GET' && history) {
    const vehicle = vehicleOf(decodeURIComponent(history[1]));
    const mission = url.searchParams.get('mission') ?? '';
    const h = vehicle.history(mission);
    if (!h) throw new HttpError(404, `no mission "${mission}" of ${vehicle.id} is kept`);
    return send(res, 200, h);
  }
  const events = path.match(/^\/v1\/vehicles\/([^/]+)\/events$/);
  if (m === 'GET' && events) return watch(req, res, vehicleOf(decodeURIComponent(events[1])));
  if (m === 'GET' && path === '/v1/map') {
    return send(res, 200, { path: 'mock/grid.osm', ways: 9, edges: roads.edges.length, nodes: roads.nodes.length,
                            intersections: 6, roadKm: roads.edges.length * 0.1, bboxMap: BBOX, osmLandmarks: 8,
                            landmarkTags: {}, loadMs: 1, buildings: 0, landmarkRevision: String(revision) });
  }
  if (m === 'GET' && path === '/v1/map/roads') return send(res, 200, roads);
  if (m === 'GET' && path === '/v1/vehicles') return send(res, 200, { vehicles: [...vehicles.keys()].map((id) => ({ id })) });
  if (m === 'GET' && path === '/v1/landmarks') {
    const limit = Number(url.searchParams.get('limit') || 0) || landmarks.length;
    return send(res, 200, { landmarks: landmarks.slice(0, limit), truncated: limit < landmarks.length });
  }
  if (m === 'GET' && path === '/v1/landmarks:search') {
    const q = url.searchParams.get('q') ?? '';
    const k = Number(url.searchParams.get('k') || 10);
    const hits = ranked(describe(q).description).filter((h) => h.score > 0.2).slice(0, k);
    return send(res, 200, { results: hits.map(({ landmark, score }) => ({ landmark, score })), encoder: 'mock-words' });
  }
  if (m === 'POST' && path === '/v1/landmarks') {
    needOperator(r);
    const b = await body(req, ['position', 'positionMap', 'tag', 'source']);
    const p = b.positionMap;
    if (!p || !Number.isFinite(p.x) || !Number.isFinite(p.y)) throw new HttpError(400, 'give position_map {x, y} in meters');
    const landmark = { id: `user-${++userIds}`, position: toLatLon(p), positionMap: { x: p.x, y: p.y }, tag: checkTag(b.tag),
                       source: 'LANDMARK_SOURCE_USER', osmRef: '', revision: String(++revision) };
    landmarks.push(landmark);
    return send(res, 200, landmark);
  }
  const one = path.match(/^\/v1\/landmarks\/(.+)$/);
  if (one && (m === 'PATCH' || m === 'DELETE')) {
    needOperator(r);
    const id = decodeURIComponent(one[1]);
    const landmark = landmarks.find((l) => l.id === id);
    if (!landmark) throw new HttpError(404, `no landmark "${id}"`);
    if (m === 'DELETE') {
      landmarks = landmarks.filter((l) => l !== landmark);
      return send(res, 200, { revision: String(++revision) });
    }
    const b = await body(req, ['tag', 'updateMask', 'position', 'positionMap']);
    landmark.tag = checkTag(b.tag);
    landmark.revision = String(++revision);
    return send(res, 200, landmark);
  }
  if (m === 'GET' && path === '/v1/findings') {
    needOperator(r);
    return send(res, 200, { findings: listFindings(url.searchParams) });
  }
  const decision = path.match(/^\/v1\/findings\/(.+):(accept|reject)$/);
  if (m === 'POST' && decision) {
    needOperator(r);
    return send(res, 200, decide(decodeURIComponent(decision[1]), decision[2], NAMES[r]));
  }
  if (m === 'POST' && (path === '/v1/goals' || path === '/v1/goals:resolve')) {
    const request = await body(req, GOAL_FIELDS);
    if (request.options && r !== 'operator') throw new HttpError(403, 'mission options need the operator role');
    return send(res, 200, path === '/v1/goals' ? submit(request) : resolve(request));
  }
  throw new HttpError(404, `no route ${m} ${path}`);
}

function watch(req, res, vehicle) {
  res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-store', Connection: 'keep-alive' });
  const write = (status) => res.write(`event: status\ndata: ${JSON.stringify(status)}\n\n`);
  write(vehicle.status());
  const set = watchers.get(vehicle.id);
  const watcher = { write, res, sentAt: Date.now() };
  set.add(watcher);
  const ping = setInterval(() => res.write(': ping\n\n'), 15000);
  req.on('close', () => {
    clearInterval(ping);
    set.delete(watcher);
  });
}

async function staticFile(req, res, url) {
  const rel = normalize(decodeURIComponent(url.pathname === '/' ? '/index.html' : url.pathname)).replace(/^(\.\.[/\\])+/, '');
  try {
    const data = await readFile(join(DIST, rel));
    res.writeHead(200, { 'Content-Type': TYPES[extname(rel)] ?? 'application/octet-stream' });
    res.end(data);
  } catch {
    res.writeHead(404, { 'Content-Type': 'text/plain' });
    res.end(`not found: ${url.pathname} (did you run npm run build?)\n`);
  }
}

// 10 Hz: each vehicle steps; its watchers get every tick while it drives, one a second otherwise.
setInterval(() => {
  for (const vehicle of vehicles.values()) {
    const driving = vehicle.active();
    vehicle.step(0.1);
    if (driving) vehicle.record(vehicle.status({ particles: false }));
    for (const w of watchers.get(vehicle.id)) {
      if (driving || Date.now() - w.sentAt >= 1000) {
        w.sentAt = Date.now();
        w.write(vehicle.status());
      }
    }
  }
}, 100);

const server = createServer((req, res) => {
  const url = new URL(req.url, 'http://localhost');
  const handle = url.pathname.startsWith('/v1/') ? api(req, res, url) : staticFile(req, res, url);
  handle.catch((e) => {
    const code = e instanceof HttpError ? e.code : 500;
    if (!(e instanceof HttpError)) console.error(e);
    if (!res.headersSent) send(res, code, { error: { code, status: CODES[code] ?? 'INTERNAL', message: e.message } });
  });
});
server.listen(Number(process.env.PORT ?? 0), '127.0.0.1', () => {
  console.log(`mock gateway on http://127.0.0.1:${server.address().port}/`);
});
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => process.exit(0));
