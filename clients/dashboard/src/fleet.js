// The vehicles: one SSE stream and one map layer each; the selected one feeds the side panel and
// the plots. Statuses are recorded as they arrive (state.vehicles[id]); drawing is throttled.
import { spreadAndError } from './status_panel.js';
import { throttle, num } from './util.js';
import { VehicleLayer } from './vehicle_layer.js';
import { VehicleStream } from './vehicle_stream.js';

const DRAW_MS = 100;  // at most 10 redraws a second, however fast the pilot ticks

export class Fleet {
  // options: {api, mapView, panel, uncertainty, latency, select (HTMLSelectElement), missionSelect
  //           (HTMLSelectElement: the current mission or a recent one in the plots), state,
  //           showTruth(), follow(), onStream(state) (a stream opened or dropped), say(text, kind)}
  constructor(options) {
    Object.assign(this, options);
    this.entries = new Map();  // id -> {stream, layer}
    this.draw = throttle(() => this.drawAll(), DRAW_MS);
    this.select.addEventListener('change', () => this.choose(this.select.value));
    this.missionSelect?.addEventListener('change', () => this.showMission(this.missionSelect.value));
    // What the plots show (`past`: a past mission's id, null = the current one) and the mission
    // asked for last (`wanted`), which a slower answer for an earlier choice must not replace.
    this.state.history = { vehicle: null, missionId: null, samples: 0, track: 0, past: null };
    this.wanted = null;
  }

  setVehicles(vehicles) {
    this.closeAll();
    const ids = vehicles.map((v) => v.id).filter(Boolean);
    this.select.replaceChildren(...(ids.length ? ids : ['']).map((id) => {
      const option = document.createElement('option');
      option.value = id;
      option.textContent = id || 'no vehicles';
      return option;
    }));
    for (const id of ids) {
      this.state.vehicles[id] = { status: null, missionId: null, seen: [], updates: 0, stream: 'opening' };
      const layer = new VehicleLayer(this.mapView, id);
      const stream = new VehicleStream(this.api.eventsUrl(id), {
        onStatus: (status) => this.onStatus(id, status),
        onState: (s, detail) => this.onStreamState(id, s, detail),
      });
      this.entries.set(id, { stream, layer });
      stream.open();
      this.loadTrack(id);
    }
    this.choose(ids[0] ?? null);
  }

  choose(id) {
    this.state.selected = id || null;
    if (id) this.select.value = id;
    this.uncertainty.reset();
    this.latency.reset();
    this.state.history.past = null;
    this.wanted = null;
    const v = this.state.vehicles[id];
    this.panel.setStream(v ? v.stream : 'no vehicle');
    if (id) this.loadHistory(id, '');
    this.draw();
  }

  // The track so far of every vehicle, from the gateway: a page opened mid-mission shows it.
  async loadTrack(id) {
    try {
      const h = await this.api.history(id);
      const entry = this.entries.get(id);
      const v = this.state.vehicles[id];
      if (!entry || !v || !h.missionId) return;
      if (v.missionId && v.missionId !== h.missionId) return;  // a newer mission started meanwhile
      if (!(this.state.history.past && id === this.state.selected)) entry.layer.setTrack(h.track ?? []);
    } catch (e) {
      this.say?.(`the track of ${id} did not load: ${e.message}`, 'error');
    }
  }

  // The selected vehicle's mission `missionId` ('' = the current one) into the plots, and the
  // list of its recent missions into the mission select.
  async loadHistory(id, missionId) {
    let h;
    try {
      h = await this.api.history(id, missionId);
    } catch (e) {
      this.say?.(`the history of ${id} did not load: ${e.message}`, 'error');
      return;
    }
    if (id !== this.state.selected) return;
    const past = missionId || null;
    if (past !== this.wanted) return;  // another mission was chosen meanwhile
    const v = this.state.vehicles[id];
    if (!past && v?.missionId && h.missionId && v.missionId !== h.missionId) return;
    this.uncertainty.load(h.samples ?? []);
    this.latency.load(h.samples ?? []);
    const entry = this.entries.get(id);
    if (entry && h.missionId) entry.layer.setTrack(h.track ?? [], { past: Boolean(past) });
    this.state.history = { vehicle: id, missionId: h.missionId ?? null, samples: (h.samples ?? []).length,
                           track: (h.track ?? []).length, past };
    this.fillMissions(h.missions ?? [], past);
  }

  fillMissions(missions, chosen) {
    if (!this.missionSelect) return;
    const current = document.createElement('option');
    current.value = '';
    current.textContent = 'the current mission';
    // The newest is "the current mission"; the others are past ones (from the gateway's memory or
    // its goal store), labelled by their goal when they had one. A mission the store only lists
    // (its track was not kept) is shown but cannot be chosen.
    const options = [current, ...missions.slice(1).map((m) => {
      const o = document.createElement('option');
      o.value = m.missionId;
      const started = m.started ? new Date(m.started) : null;
      const when = started && !Number.isNaN(started.getTime())
        ? started.toLocaleString([], { month: 'short', day: 'numeric', hour: '2-digit', minute: '2-digit' }) : '';
      o.textContent = [when, m.description || m.missionId, String(m.state ?? '').replace('MISSION_STATE_', ''),
                       `${num(m.distanceM, 0).toFixed(0)} m`, m.kept ? '' : 'no track kept']
        .filter(Boolean).join(' · ');
      o.title = m.goalId ? `${m.missionId} (goal ${m.goalId})` : m.missionId;
      o.disabled = !m.kept;
      o.dataset.missionId = m.missionId;
      return o;
    })];
    this.missionSelect.replaceChildren(...options);
    this.missionSelect.value = chosen ?? '';
  }

  // The mission select's list again (a mission started or ended), keeping what is shown.
  async refreshMissions(id) {
    try {
      const h = await this.api.history(id);
      if (id === this.state.selected) this.fillMissions(h.missions ?? [], this.wanted);
    } catch (e) {
      this.say?.(`the missions of ${id} did not load: ${e.message}`, 'error');
    }
  }

  showMission(missionId) {
    const id = this.state.selected;
    if (!id) return;
    this.wanted = missionId || null;
    this.loadHistory(id, missionId);
  }

  closeAll() {
    for (const { stream, layer } of this.entries.values()) {
      stream.close();
      layer.remove();
    }
    this.entries.clear();
    this.state.vehicles = {};
  }

  onStreamState(id, s, detail) {
    const v = this.state.vehicles[id];
    if (!v) return;
    v.stream = detail ? `${s}: ${detail}` : s;
    this.onStream(s);
    if (id === this.state.selected) this.panel.setStream(v.stream, s === 'open' ? 'ok' : 'warn');
  }

  onStatus(id, status) {
    const v = this.state.vehicles[id];
    if (!v) return;
    const newMission = status.missionId !== v.missionId;
    const entry = this.entries.get(id);
    const showingPast = id === this.state.selected && this.state.history.past;
    if (newMission) {
      const first = v.missionId === null;  // the stream's first status: the history has the rest
      v.missionId = status.missionId;
      v.seen = [];
      if (!first && !showingPast) entry?.layer.setTrack([]);
      if (!first && id === this.state.selected) this.refreshMissions(id);  // the last one is past now
    }
    if (!v.seen.includes(status.state)) v.seen.push(status.state);
    v.status = status;
    v.updates += 1;
    const localized = status.estimate?.health === 'LOCALIZED';  // as the gateway's track
    if (status.missionId && localized && !showingPast) entry?.layer.extendTrack(status.estimate?.pose?.pose);
    if (id === this.state.selected && !showingPast) {
      if (newMission && this.state.history.missionId !== status.missionId) {
        this.uncertainty.reset();
        this.latency.reset();
      }
      const { sd, error } = spreadAndError(status);
      if (status.estimate) this.uncertainty.push(num(status.distanceM), sd, error);
      this.latency.push(num(status.tick), status.latency);
    }
    this.draw();
  }

  drawAll() {
    const showTruth = this.showTruth();
    for (const [id, { layer }] of this.entries) {
      const status = this.state.vehicles[id]?.status;
      if (status) layer.update(status, { showTruth });
    }
    const selected = this.state.vehicles[this.state.selected];
    this.panel.render(selected?.status ?? null, this.state.lastGoal);
    const pose = selected?.status?.estimate?.pose?.pose;
    if (this.follow() && pose) this.mapView.map.panTo([num(pose.y), num(pose.x)], { animate: false });
  }
}
