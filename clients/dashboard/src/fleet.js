// The vehicles: one SSE stream and one map layer each; the selected one feeds the side panel and
// the plots. Statuses are recorded as they arrive (state.vehicles[id]); drawing is throttled.
import { spreadAndError } from './status_panel.js';
import { throttle, num } from './util.js';
import { VehicleLayer } from './vehicle_layer.js';
import { VehicleStream } from './vehicle_stream.js';

const DRAW_MS = 100;  // at most 10 redraws a second, however fast the pilot ticks

export class Fleet {
  // options: {api, mapView, panel, uncertainty, latency, select (HTMLSelectElement), state,
  //           showTruth(), follow(), onStream(state) (a stream opened or dropped)}
  constructor(options) {
    Object.assign(this, options);
    this.entries = new Map();  // id -> {stream, layer}
    this.draw = throttle(() => this.drawAll(), DRAW_MS);
    this.select.addEventListener('change', () => this.choose(this.select.value));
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
    }
    this.choose(ids[0] ?? null);
  }

  choose(id) {
    this.state.selected = id || null;
    if (id) this.select.value = id;
    this.uncertainty.reset();
    this.latency.reset();
    const v = this.state.vehicles[id];
    this.panel.setStream(v ? v.stream : 'no vehicle');
    this.draw();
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
    if (newMission) {
      v.missionId = status.missionId;
      v.seen = [];
    }
    if (!v.seen.includes(status.state)) v.seen.push(status.state);
    v.status = status;
    v.updates += 1;
    if (id === this.state.selected) {
      if (newMission) {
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
