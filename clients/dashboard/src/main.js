// The dashboard's wiring: the token, the gateway connection, loading the map, landmarks, audit
// findings (operators) and vehicles, and the map's click modes (annotate / go here).
// window.__dashboard = {map, state, …} exposes the live state for tests and for a person at the console.
import { Api } from './api.js';
import { AuditTools } from './audit.js';
import { ConnectionMonitor } from './connection.js';
import { Fleet } from './fleet.js';
import { FindingsLayer } from './findings_layer.js';
import { MapView } from './map_view.js';
import { OperatorTools } from './operator.js';
import { LatencyPlot, UncertaintyPlot } from './plots.js';
import { RiderTools } from './rider.js';
import { StatusPanel } from './status_panel.js';
import { polylineMidpoint } from './geometry.js';
import { byTestId, el, fmt } from './util.js';

const TOKEN_KEY = 'altpilot.dashboard.token';
const LANDMARK_LIMIT = 10000;

const state = {
  connection: 'connecting', auth: 'none', role: null, mode: 'none', landmarkCount: 0, landmarks: [],
  roads: [], mapInfo: null, vehicles: {}, selected: null, lastGoal: null, lastResolution: null, loaded: false,
};

const ui = {
  token: byTestId('token'), auth: byTestId('auth'), connection: byTestId('connection'),
  message: byTestId('message'), annotate: byTestId('annotate'), goHere: byTestId('go-here'),
  modeHint: byTestId('mode-hint'), showTruth: byTestId('show-truth'), follow: byTestId('follow'),
  goalText: byTestId('goal-text'), search: byTestId('search'), results: byTestId('search-results'),
  landmarkCount: byTestId('landmark-count'), mapName: byTestId('map-name'),
};

function say(text, kind = 'info') {
  ui.message.textContent = text;
  ui.message.className = `message ${kind}`;
  ui.message.dataset.kind = kind;
}

function setPill(node, text, kind) {
  node.textContent = text;
  node.className = `pill ${kind}`;
}

// ?token= wins over the stored one, and is then taken out of the address bar and history.
function initialToken() {
  const url = new URL(window.location.href);
  const fromUrl = url.searchParams.get('token');
  if (fromUrl !== null) {
    localStorage.setItem(TOKEN_KEY, fromUrl);
    url.searchParams.delete('token');
    window.history.replaceState(null, '', url.pathname + url.search + url.hash);
    return fromUrl;
  }
  return localStorage.getItem(TOKEN_KEY) ?? '';
}

let token = initialToken();
ui.token.value = token;

function showAuth() {
  if (state.auth === 'none') return setPill(ui.auth, 'no token: paste a rider or operator token', 'warn');
  if (state.auth === 'checking') return setPill(ui.auth, 'checking token…', '');
  if (state.auth === 'accepted') {
    return setPill(ui.auth, state.role ? `token ok · ${state.role}` : 'token ok · role shows at the first edit', 'ok');
  }
  setPill(ui.auth, state.authDetail, 'bad');
}

function learnRole(role) {
  state.role = role.toLowerCase();
  showAuth();
  audit.roleChanged(state.role);
}

const api = new Api({ token: () => token, onUnreachable: () => monitor.check(), onRole: learnRole });
const mapView = new MapView(byTestId('map'), { onClick: (p) => onMapClick(p) });
const rider = new RiderTools({
  api, say, vehicle: () => state.selected, result: byTestId('goal-result'),
  onGoal: (record, resolution) => {
    if (record) state.lastGoal = record;
    state.lastResolution = resolution;
    const chosen = resolution?.landmark?.landmark;
    if (chosen) mapView.highlight([chosen], { pan: false });
  },
});
const operator = new OperatorTools({
  api, mapView, say, learnRole, drive: (landmark) => rider.submitLandmark(landmark),
  reload: async (added) => {
    if (added) renderLandmarks([...state.landmarks, added]);  // at once, before the list comes back
    await loadLandmarks().catch((e) => say(`the landmark list did not reload: ${e.message}`, 'error'));
  },
});
const audit = new AuditTools({
  api, layer: new FindingsLayer(mapView), say, learnRole,
  reloadLandmarks: () => loadLandmarks(),
  ui: { panel: byTestId('findings-panel'), count: byTestId('findings-count'), list: byTestId('findings-list'),
        toggle: byTestId('findings-toggle'), legend: byTestId('findings-legend') },
});
state.findings = audit.state;
const fleet = new Fleet({
  api, mapView, state, panel: new StatusPanel(byTestId('vehicle-panel')),
  uncertainty: new UncertaintyPlot(byTestId('uncertainty-plot')),
  latency: new LatencyPlot(byTestId('latency'), byTestId('latency-readout')),
  select: byTestId('vehicle'), missionSelect: byTestId('mission-select'), say,
  showTruth: () => ui.showTruth.checked, follow: () => ui.follow.checked,
  // A stream that drops or comes back is news about the gateway: check it now, not at the next poll.
  onStream: (s) => {
    if ((s === 'retrying' && state.connection === 'connected') || (s === 'open' && state.connection === 'unreachable')) {
      monitor.check();
    }
  },
});

function renderLandmarks(landmarks, truncated = false) {
  state.landmarks = landmarks;
  state.landmarkCount = mapView.setLandmarks(landmarks, (l) => operator.popupFor(l));
  ui.landmarkCount.textContent = truncated ? `(the first ${state.landmarkCount}; the list was cut)`
    : `(${state.landmarkCount})`;
}

async function loadLandmarks() {
  const answer = await api.landmarks(LANDMARK_LIMIT);
  renderLandmarks(answer.landmarks ?? [], answer.truncated);
}

const RETRY_LOAD_MS = 5000;
let loading = null;
let retryTimer = null;

function retryLoadLater() {
  clearTimeout(retryTimer);
  retryTimer = setTimeout(() => { if (!state.loaded) loadAll(); }, RETRY_LOAD_MS);
}

// Validates the token (GET /v1/landmarks), then loads the map, roads and vehicles.
function loadAll() {
  loading ??= (async () => {
    if (!token) {
      state.auth = 'none';
      return showAuth();
    }
    state.auth = 'checking';
    showAuth();
    try {
      await loadLandmarks();
    } catch (e) {
      if (e.unreachable) return;  // the monitor says so, and loads again when the gateway is back
      state.auth = e.httpStatus === 401 ? 'rejected' : 'error';
      state.authDetail = e.httpStatus === 401 ? `token rejected/expired: ${e.message}`
        : `cannot check the token: ${e.message}`;
      showAuth();
      if (e.httpStatus !== 401) retryLoadLater();  // 429, 5xx: the gateway may answer in a moment
      return say(state.authDetail, 'error');
    }
    state.auth = 'accepted';
    showAuth();
    if (state.role !== 'rider') audit.load();  // says nothing; its answer also tells the role
    const [info, roads, vehicles] = await Promise.allSettled([api.mapInfo(), api.roads(), api.vehicles()]);
    const problems = [];
    if (info.status === 'fulfilled') {
      state.mapInfo = info.value;
      ui.mapName.textContent = `${info.value.path || 'map'} · ${fmt(info.value.roadKm, 1)} km of road`;
    } else problems.push(`map: ${info.reason.message}`);
    if (roads.status === 'fulfilled') {
      state.roads = roads.value.edges ?? [];
      mapView.setRoads(roads.value);
    } else problems.push(`roads: ${roads.reason.message}`);
    if (!(state.mapInfo && mapView.fitBox(state.mapInfo.bboxMap))) mapView.fitRoads();
    if (vehicles.status === 'fulfilled') fleet.setVehicles(vehicles.value.vehicles ?? []);
    else problems.push(`vehicles: ${vehicles.reason.message}`);
    if (problems.length) {
      retryLoadLater();
      return say(`not everything loaded (${problems.join('; ')}); trying again in ${RETRY_LOAD_MS / 1000} s`, 'error');
    }
    state.loaded = true;
    const vehicleCount = Object.keys(state.vehicles).length;
    say(`loaded ${state.roads.length} roads, ${state.landmarkCount} landmarks, ${vehicleCount} vehicle(s)`, 'ok');
  })().finally(() => { loading = null; });
  return loading;
}

const monitor = new ConnectionMonitor(api, {
  onChange: ({ state: s, retryInS, detail }) => {
    const was = state.connection;
    state.connection = s;
    if (s === 'connected') setPill(ui.connection, 'connected', 'ok');
    else if (s === 'unreachable') {
      setPill(ui.connection, `gateway unreachable — retrying in ${retryInS} s`, 'bad');
      ui.connection.title = detail || '';
    } else setPill(ui.connection, 'connecting…', '');
    if (s === 'connected' && was !== 'connected') {
      if (!state.loaded) loadAll();
      else {
        loadLandmarks().catch(() => {});
        audit.load();
      }
    }
  },
});

function setMode(mode) {
  state.mode = state.mode === mode ? 'none' : mode;
  ui.annotate.setAttribute('aria-pressed', String(state.mode === 'annotate'));
  ui.goHere.setAttribute('aria-pressed', String(state.mode === 'goto'));
  ui.modeHint.textContent = { none: '', annotate: 'click the map where the new landmark is',
                              goto: 'click a road to send the car there' }[state.mode];
  mapView.setCursor(state.mode);
  if (state.mode === 'none') mapView.closePopup();
}

function onMapClick(point) {
  if (state.mode === 'annotate') operator.beginAnnotate(point);
  else if (state.mode === 'goto') {
    setMode('none');
    rider.submitPoint(point);
  }
}

async function search(query) {
  const q = query.trim();
  ui.results.replaceChildren();
  if (!q) return mapView.clearHighlight();
  try {
    const answer = await api.search(q, 10);
    const results = answer.results ?? [];
    mapView.highlight(results.map((r) => r.landmark).filter(Boolean));
    ui.results.replaceChildren(...results.map((r) => el('li', {}, [el('button', {
      type: 'button', class: 'link', onclick: () => {
        mapView.highlight([r.landmark]);
        mapView.openLandmark(r.landmark.id);
      },
    }, [r.landmark.tag, ' ', el('span', { class: 'score', text: fmt(r.score, 2) })])])));
    if (results.length) say(`${results.length} match(es) for "${q}" (${answer.encoder || 'encoder ?'})`, 'ok');
    else say(`nothing matches "${q}"`, 'info');
  } catch (e) {
    say(`search failed: ${e.message}`, 'error');
  }
}

document.getElementById('token-form').addEventListener('submit', (event) => {
  event.preventDefault();
  token = ui.token.value.trim();
  localStorage.setItem(TOKEN_KEY, token);
  state.role = null;
  state.loaded = false;
  fleet.closeAll();
  audit.reset();
  (loading ?? Promise.resolve()).then(() => loadAll());  // after a load with the old token ends
});
document.getElementById('goal-form').addEventListener('submit', (event) => {
  event.preventDefault();
  rider.submitText(ui.goalText.value);
});
byTestId('goal-resolve').addEventListener('click', () => rider.submitText(ui.goalText.value, { preview: true }));
document.getElementById('search-form').addEventListener('submit', (event) => {
  event.preventDefault();
  search(ui.search.value);
});
ui.annotate.addEventListener('click', () => setMode('annotate'));
ui.goHere.addEventListener('click', () => setMode('goto'));
ui.showTruth.addEventListener('change', () => fleet.draw());
document.addEventListener('keydown', (event) => {
  if (event.key === 'Escape' && state.mode !== 'none') setMode('none');
});

window.__dashboard = {
  map: mapView.map, state, mapView, fleet, audit, plots: { uncertainty: fleet.uncertainty, latency: fleet.latency },
  roadMidpoints: () => state.roads.map((e) => ({ edgeId: e.id, ...polylineMidpoint(e.polyline ?? []) })),
};
showAuth();
monitor.start();
