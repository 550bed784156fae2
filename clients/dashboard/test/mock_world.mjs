// The mock gateway's world: a 5 x 4 grid of roads (100 m blocks, map frame in meters), a few
// landmarks, a toy goal resolver, and a vehicle that drives a mission LOCALIZING -> DRIVING ->
// ARRIVED in about ten seconds, reporting MissionStatus as the pilot would (protobuf JSON).

const COLS = 5;
const ROWS = 4;
const X0 = -200;
const Y0 = -150;
const BLOCK = 100;
export const MAX_SNAP_M = 30;

const nodeAt = (i, j) => ({ x: X0 + i * BLOCK, y: Y0 + j * BLOCK });
const major = (i, j, horizontal) => (horizontal ? j === 1 : i === 2);

export function makeRoads() {
  const nodes = [];
  for (let j = 0; j < ROWS; j++) for (let i = 0; i < COLS; i++) {
    const degree = (i > 0) + (i < COLS - 1) + (j > 0) + (j < ROWS - 1);
    nodes.push({ id: j * COLS + i, position: nodeAt(i, j), degree, osmNodeId: '0' });
  }
  const edges = [];
  const add = (i, j, di, dj) => {
    const a = nodeAt(i, j);
    const b = nodeAt(i + di, j + dj);
    const big = major(i, j, dj === 0);
    edges.push({ id: edges.length, fromNode: j * COLS + i, toNode: (j + dj) * COLS + i + di,
                 polyline: [a, { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 }, b], lengthM: BLOCK,
                 widthM: big ? 10 : 6, highway: big ? 'primary' : 'residential',
                 name: dj === 0 ? `Row ${j + 1} Street` : `Column ${i + 1} Avenue`, forward: true, backward: true,
                 osmWayId: '0' });
  };
  for (let j = 0; j < ROWS; j++) for (let i = 0; i < COLS - 1; i++) add(i, j, 1, 0);
  for (let i = 0; i < COLS; i++) for (let j = 0; j < ROWS - 1; j++) add(i, j, 0, 1);
  return { nodes, edges };
}

export const BBOX = { min: { x: X0 - 20, y: Y0 - 20 }, max: { x: X0 + (COLS - 1) * BLOCK + 20, y: Y0 + (ROWS - 1) * BLOCK + 20 } };

export const toLatLon = (p) => ({ lat: 51.18 + p.y / 111320, lon: 14.42 + p.x / (111320 * Math.cos((51.18 * Math.PI) / 180)) });

// The closest point on any road to p: {point, distance}.
export function nearestRoadPoint(roads, p) {
  let best = { point: null, distance: Infinity };
  for (const edge of roads.edges) {
    for (let k = 1; k < edge.polyline.length; k++) {
      const a = edge.polyline[k - 1];
      const b = edge.polyline[k];
      const dx = b.x - a.x;
      const dy = b.y - a.y;
      const t = Math.max(0, Math.min(1, ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy)));
      const q = { x: a.x + t * dx, y: a.y + t * dy };
      const d = Math.hypot(p.x - q.x, p.y - q.y);
      if (d < best.distance) best = { point: q, distance: d };
    }
  }
  return best;
}

const INTENTS = [
  { words: ['sit', 'seat', 'rest', 'bench'], description: 'bench', rule: 'intent:sit' },
  { words: ['coffee', 'cafe'], description: 'cafe', rule: 'intent:coffee' },
  { words: ['cash', 'money', 'atm'], description: 'atm', rule: 'intent:cash' },
  { words: ['medicine', 'pharmacy'], description: 'pharmacy', rule: 'intent:medicine' },
  { words: ['bus'], description: 'bus stop', rule: 'phrase' },
  { words: ['eat', 'food', 'hungry'], description: 'food', rule: 'intent:food' },
];
const RELATED = { bench: { park: 0.45, cafe: 0.3 }, food: { cafe: 0.61, restaurant: 0.63 }, cafe: { restaurant: 0.4 } };

export function describe(text) {
  const words = text.toLowerCase().match(/[a-z]+/g) ?? [];
  const intent = INTENTS.find((it) => it.words.some((w) => words.includes(w)));
  if (intent) return { description: intent.description, rule: intent.rule };
  const stop = new Set(['take', 'me', 'to', 'the', 'a', 'an', 'drive', 'go', 'please', 'nearest', 'somewhere', 'i', 'can']);
  return { description: words.filter((w) => !stop.has(w)).join(' ') || text.trim(), rule: 'phrase' };
}

export function similarity(description, tag) {
  const d = description.toLowerCase();
  const t = tag.toLowerCase();
  if (d === t) return 0.92;
  const related = RELATED[d]?.[t];
  if (related) return related;
  const dw = new Set(d.split(' '));
  const overlap = t.split(' ').filter((w) => dw.has(w)).length;
  return overlap ? 0.5 + 0.3 * (overlap / dw.size) : 0.05;
}

export function initialLandmarks() {
  const osm = [['bench', -150, -42], ['cafe', 56, 58], ['atm', 108, -120], ['pharmacy', -192, 118],
               ['bus stop', 8, 140], ['restaurant', 150, 42], ['park', -60, 108], ['post office', -108, -140]];
  return osm.map(([tag, x, y], k) => ({ id: `node/${1001 + k}`, position: toLatLon({ x, y }), positionMap: { x, y }, tag,
                                        source: 'LANDMARK_SOURCE_OSM', osmRef: `node/${1001 + k}`, revision: String(k + 1) }));
}

// The landmark audit's open findings about initialLandmarks(), as the gateway prints a Finding
// (protobuf JSON with every primitive field; appliedRevision, a uint64, as a string): one of each
// kind. Ids hold ':', '/' and '#', as real ones do.
export function initialFindings(landmarks) {
  const byId = new Map(landmarks.map((l) => [l.id, l]));
  const finding = (fields) => ({ landmarkId: '', tag: '', proposedTag: '', confidence: 0, passes: 0, seen: 0, drives: 0,
                                 detections: 0, positionSdM: 0, status: 'OPEN', resolvedBy: '', appliedRevision: '0',
                                 ...fields });
  const about = (kind, id, fields = {}) => {
    const l = byId.get(id);
    const proposed = fields.proposedPositionMap ?? l.positionMap;
    return finding({ id: `${kind.toLowerCase()}:${id}`, kind, landmarkId: id, tag: l.tag, position: l.position,
                     proposedPosition: toLatLon(proposed), positionMap: l.positionMap, proposedPositionMap: proposed,
                     ...fields });
  };
  const cluster = { x: 30, y: -62 };
  return [
    about('LIKELY_MISSING', 'node/1008', { confidence: 0.97, passes: 6, seen: 0, drives: 4 }),
    about('LIKELY_MISPLACED', 'node/1003', { confidence: 0.94, passes: 5, seen: 5, drives: 3, detections: 9,
                                             positionSdM: 1.3, proposedPositionMap: { x: 118, y: -112 } }),
    about('LIKELY_MISLABELED', 'node/1007', { proposedTag: 'playground', confidence: 0.92, passes: 7, seen: 1, drives: 4,
                                              detections: 5, positionSdM: 1.6 }),
    finding({ id: 'new:car-1/car-1-m0/3#0', kind: 'CANDIDATE_NEW', proposedTag: 'bike rack', confidence: 0.98, drives: 3,
              detections: 6, positionSdM: 1.1, position: toLatLon(cluster), proposedPosition: toLatLon(cluster),
              positionMap: cluster, proposedPositionMap: cluster }),
  ];
}

// Grid route from a road point to another: to the nearest node, along x, then along y, to the goal.
function planRoute(from, to) {
  const snap = (p) => ({ x: X0 + Math.round((p.x - X0) / BLOCK) * BLOCK, y: Y0 + Math.round((p.y - Y0) / BLOCK) * BLOCK });
  const a = snap(from);
  const b = snap(to);
  const points = [from, a, { x: b.x, y: a.y }, b, to];
  return points.filter((p, k) => k === 0 || Math.hypot(p.x - points[k - 1].x, p.y - points[k - 1].y) > 1e-6);
}

function along(route, s) {
  for (let k = 1; k < route.length; k++) {
    const a = route[k - 1];
    const b = route[k];
    const d = Math.hypot(b.x - a.x, b.y - a.y);
    if (s <= d || k === route.length - 1) {
      const f = d > 0 ? Math.min(1, Math.max(0, s / d)) : 1;
      return { x: a.x + f * (b.x - a.x), y: a.y + f * (b.y - a.y), theta: Math.atan2(b.y - a.y, b.x - a.x) };
    }
    s -= d;
  }
  return { ...route[0], theta: 0 };
}

const routeLength = (route) => route.slice(1).reduce((sum, p, k) => sum + Math.hypot(p.x - route[k].x, p.y - route[k].y), 0);

function gaussian() {
  return Math.sqrt(-2 * Math.log(1 - Math.random())) * Math.cos(2 * Math.PI * Math.random());
}

const KEPT_MISSIONS = 8;  // as the gateway: the last 8 missions per vehicle, newest first

export class MockVehicle {
  // failAfterS: a mission FAILS this long after it starts (to test how failures are reported).
  constructor(id, start, { failAfterS = Infinity } = {}) {
    this.id = id;
    this.failAfterS = failAfterS;
    this.pose = { ...start, theta: 0 };
    this.tick = 0;
    this.mission = null;
    this.missions = 0;
    this.kept = [];  // {summary, track, samples}, newest first
  }

  // Starts a mission to a road point; returns the mission id.
  start(goal, description, landmarkId, goalId = '') {
    this.missions += 1;
    const route = planRoute(this.pose, goal);
    this.mission = { id: `${this.id}-m${this.missions}`, goal, description, landmarkId, route, length: routeLength(route),
                     s: 0, t: 0, speed: 0, state: 'MISSION_STATE_LOCALIZING', localizedAfterM: -1 };
    this.kept.unshift({ summary: { missionId: this.mission.id, state: this.mission.state, timeS: 0, distanceM: 0, samples: 0,
                                   started: new Date().toISOString(), goalId, description, kept: true },
                        track: [], samples: [] });
    this.kept.length = Math.min(this.kept.length, KEPT_MISSIONS);
    return this.mission.id;
  }

  // Adds a status of the current mission to its history, as the gateway records what it streams:
  // a sample per status, the estimate's track while LOCALIZED (a point per 1 m).
  record(status) {
    const h = this.kept[0];
    if (!h || h.summary.missionId !== status.missionId) return;
    const pose = status.estimate.pose.pose;
    h.samples.push({ tick: status.tick, timeS: status.timeS, distanceM: status.distanceM,
                     spreadM: Math.sqrt(status.estimate.positionVarianceM2),
                     errorM: Math.hypot(pose.x - status.truthPose.x, pose.y - status.truthPose.y), latency: status.latency });
    const last = h.track[h.track.length - 1];
    if (status.estimate.health === 'LOCALIZED' && (!last || Math.hypot(pose.x - last.x, pose.y - last.y) >= 1)) {
      h.track.push({ x: pose.x, y: pose.y });
    }
    Object.assign(h.summary, { state: status.state, timeS: status.timeS, distanceM: status.distanceM,
                               samples: h.samples.length });
  }

  // VehicleHistory of `missionId` ('' = the newest); null when it is not kept.
  history(missionId = '') {
    const h = missionId ? this.kept.find((k) => k.summary.missionId === missionId) : this.kept[0];
    const missions = this.kept.map((k) => ({ ...k.summary }));
    if (!h) return missionId ? null : { vehicleId: this.id, missionId: '', track: [], samples: [], missions };
    return { vehicleId: this.id, missionId: h.summary.missionId, state: h.summary.state, track: h.track,
             samples: h.samples, missions };
  }

  active() {
    return this.mission && ['MISSION_STATE_LOCALIZING', 'MISSION_STATE_DRIVING'].includes(this.mission.state);
  }

  step(dt) {
    this.tick += 1;
    const m = this.mission;
    if (!this.active()) return;
    m.t += dt;
    if (m.t > this.failAfterS) {
      m.state = 'MISSION_STATE_FAILED';
      m.reason = 'localization lost for 60 m (mock)';
      m.speed = 0;
      return;
    }
    const variance = this.variance();
    if (m.state === 'MISSION_STATE_LOCALIZING' && variance < 8) {
      m.state = 'MISSION_STATE_DRIVING';
      m.localizedAfterM = m.s;
    }
    const vmax = m.state === 'MISSION_STATE_DRIVING' ? Math.min(25, Math.max(4, m.length / 7)) : 2;
    m.speed = Math.min(vmax, m.speed + 6 * dt);
    m.s = Math.min(m.length, m.s + m.speed * dt);
    this.pose = along(m.route, m.s);
    if (m.state === 'MISSION_STATE_DRIVING' && m.length - m.s < 0.3) {
      m.state = 'MISSION_STATE_ARRIVED';
      m.speed = 0;
    }
  }

  variance() {
    const m = this.mission;
    if (!m) return 0.2;
    return (0.15 + 300 * Math.exp(-2.5 * m.t)) * (1 + 0.3 * Math.sin(m.s / 20) ** 2);
  }

  // MissionStatus in protobuf JSON: every field printed, uint64 as strings, enums as names.
  status({ particles = true } = {}) {
    const m = this.mission;
    const variance = this.variance();
    const sd = Math.sqrt(variance);
    const t = m ? m.t : 0;
    const truth = this.pose;
    const est = { x: truth.x + 0.5 * sd * Math.sin(1.3 * t), y: truth.y + 0.4 * sd * Math.cos(0.9 * t), theta: truth.theta };
    const c = Math.cos(truth.theta);
    const s = Math.sin(truth.theta);
    const [a, b] = [0.65 * variance, 0.35 * variance];
    const cov = [a * c * c + b * s * s, (a - b) * c * s, 0, (a - b) * c * s, a * s * s + b * c * c, 0, 0, 0, 0.01];
    const cloud = particles ? Array.from({ length: 120 }, () => {
      const u = Math.sqrt(a) * gaussian();
      const v = Math.sqrt(b) * gaussian();
      return { x: est.x + c * u - s * v, y: est.y + s * u + c * v, theta: est.theta + 0.1 * gaussian(), weight: 1 / 120 };
    }) : [];
    const windowPts = [];
    if (m) for (let d = m.s; d <= Math.min(m.length, m.s + 15); d += 1) windowPts.push(along(m.route, d));
    const lat = { vehicleMs: 2 + Math.random(), perceptionMs: 15 + 5 * Math.random(), localizationMs: 8 + 3 * Math.random(),
                  plannerMs: 1.5 + Math.random(), tickMs: 0 };
    lat.tickMs = lat.vehicleMs + lat.perceptionMs + lat.localizationMs + lat.plannerMs + 1;
    const health = variance < 8 ? 'LOCALIZED' : 'LOCALIZING';
    return {
      missionId: m ? m.id : '', state: m ? m.state : 'MISSION_STATE_IDLE', reason: m?.reason ?? '', safeStop: false,
      tick: String(this.tick), timeS: this.tick * 0.1,
      goal: m ? { xy: m.goal, description: m.description, landmarkId: m.landmarkId } : { description: '', landmarkId: '' },
      goalOnRoad: m ? m.goal : { x: 0, y: 0 },
      estimate: { sessionId: this.id, timeS: this.tick * 0.1, updates: String(this.tick), method: 'altpilot',
                  pose: { pose: est, covariance: cov }, positionVarianceM2: variance, headingSdRad: 0.1, ess: 80,
                  particleCount: 2000, health, recovering: false, motionOnly: false, particles: cloud,
                  landmarkQueries: [], unknownMatches: 0, odometryScale: 1.0 },
      route: m ? m.route.map(({ x, y }) => ({ x, y })) : [], routeLengthM: m ? m.length : 0,
      waypoints: windowPts.map(({ x, y }) => ({ x, y })), remainingM: m ? m.length - m.s : 0,
      command: { steer: 0, throttle: m && this.active() ? 0.3 : 0, brake: this.active() ? 0 : 1 },
      speedMS: m ? m.speed : 0, latency: lat, distanceM: m ? m.s : 0, localizedAfterM: m ? m.localizedAfterM : -1,
      hasTruth: true, truthPose: truth, truthDistanceM: m ? m.s : 0,
    };
  }
}
