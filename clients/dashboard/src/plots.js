// uPlot charts: the localization uncertainty along the drive (x = odometry distance, y = the
// posterior's position spread sqrt(positionVarianceM2), log scale, and the error against the truth
// when the status has it), and the per-stage latency of the last ticks. Redraws are throttled.
import uPlot from 'uplot';
import { fmt, num, throttle } from './util.js';

const MAX_POINTS = 20000;  // past this the uncertainty series is thinned to every other point
const LATENCY_TICKS = 300;
const STAGES = [
  ['vehicleMs', 'vehicle', '#495057'], ['perceptionMs', 'perception', '#1971c2'],
  ['localizationMs', 'localization', '#c2255c'], ['plannerMs', 'planner', '#2f9e44'],
  ['tickMs', 'tick', '#e8590c'],
];

function sized(container, height) {
  return { width: Math.max(200, container.clientWidth - 8), height };
}

function watchSize(container, plot, height) {
  new ResizeObserver(() => plot.setSize(sized(container, height))).observe(container);
}

export class UncertaintyPlot {
  constructor(container, { height = 175 } = {}) {
    this.data = [[], [], []];
    this.plot = new uPlot({
      ...sized(container, height),
      title: 'position spread along the drive',
      scales: { x: { time: false }, y: { distr: 3, log: 10 } },
      legend: { live: false },
      axes: [{ label: 'driven m' }, { label: 'm', size: 50 }],
      series: [
        { label: 'distance m', value: (u, v) => fmt(v, 0) },
        { label: '1σ spread m', stroke: '#c2255c', width: 2, value: (u, v) => fmt(v, 2) },
        { label: 'error vs truth m', stroke: '#1971c2', width: 1.5, dash: [4, 3], value: (u, v) => fmt(v, 2),
          spanGaps: false },
      ],
    }, this.data, container);
    watchSize(container, this.plot, height);
    this.redraw = throttle(() => this.plot.setData(this.data), 250);
  }

  reset() {
    this.data = [[], [], []];
    this.plot.setData(this.data);
  }

  // A mission's history from the gateway (VehicleHistory.samples): replaces what is drawn.
  load(samples) {
    this.reset();
    for (const s of samples) this.push(num(s.distanceM, 0), num(s.spreadM), s.errorM === undefined ? null : num(s.errorM));
  }

  // One status: distanceM (m), the spread sd (m) and the truth error (m, or null).
  push(distanceM, sd, error) {
    const [xs] = this.data;
    if (!Number.isFinite(distanceM) || !Number.isFinite(sd)) return;
    if (xs.length > 0 && distanceM < xs[xs.length - 1]) return;  // x must not go back (uPlot needs it sorted)
    this.data[0].push(distanceM);
    this.data[1].push(Math.max(sd, 1e-3));  // log scale: no zeros
    this.data[2].push(Number.isFinite(error) ? Math.max(error, 1e-3) : null);
    if (xs.length > MAX_POINTS) this.data = this.data.map((s) => s.filter((_, i) => i % 2 === 0));
    this.redraw();
  }
}

export class LatencyPlot {
  constructor(container, readout, { height = 175 } = {}) {
    this.readout = readout;
    this.data = [[], ...STAGES.map(() => [])];
    this.plot = new uPlot({
      ...sized(container, height),
      title: 'stage latency per tick',
      scales: { x: { time: false } },
      legend: { live: false },
      axes: [{ label: 'tick' }, { label: 'ms', size: 50 }],
      series: [{ label: 'tick', value: (u, v) => fmt(v, 0) },
               ...STAGES.map(([, label, stroke]) => ({ label, stroke, width: 1.5, value: (u, v) => fmt(v, 1) }))],
    }, this.data, container);
    watchSize(container, this.plot, height);
    this.redraw = throttle(() => this.plot.setData(this.data), 250);
    this.lastTick = -Infinity;
  }

  reset() {
    this.data = [[], ...STAGES.map(() => [])];
    this.lastTick = -Infinity;
    this.plot.setData(this.data);
  }

  // The last LATENCY_TICKS samples of a mission's history (VehicleHistory.samples).
  load(samples) {
    this.reset();
    for (const s of samples.slice(-LATENCY_TICKS)) this.push(num(s.tick), s.latency ?? {});
  }

  push(tick, latency) {
    if (!latency) return;
    this.readout.textContent = STAGES.map(([key, label]) => `${label} ${fmt(num(latency[key]), 1)}`).join(' · ')
      + ' ms';
    if (!Number.isFinite(tick) || tick <= this.lastTick) return;
    this.lastTick = tick;
    this.data[0].push(tick);
    STAGES.forEach(([key], i) => this.data[i + 1].push(num(latency[key], null)));
    if (this.data[0].length > LATENCY_TICKS) this.data.forEach((s) => s.shift());
    this.redraw();
  }
}
