// What one vehicle's MissionStatus draws on the map: the estimated pose (heading arrow) with its
// 2-sigma position ellipse, the particle subsample (canvas), the planned route, the 15 m waypoint
// window, the goal, and the true pose when the status carries it (simulation / evaluation).
import L from 'leaflet';
import { covarianceEllipse, toLatLng, xyBlock } from './geometry.js';
import { num } from './util.js';

const ARROW_SVG = '<svg viewBox="-12 -12 24 24" width="24" height="24" aria-hidden="true">'
  + '<path d="M11 0 L-8 -7.5 L-4 0 L-8 7.5 Z"/></svg>';

function arrowIcon(className, label) {
  const text = label.replace(/[&<>"]/g, (c) => `&#${c.charCodeAt(0)};`);
  return L.divIcon({ className: `vehicle-arrow ${className}`, iconSize: [24, 24], iconAnchor: [12, 12],
                     html: `${ARROW_SVG}${label ? `<span class="vehicle-label">${text}</span>` : ''}` });
}

const finitePose = (p) => p && Number.isFinite(num(p.x)) && Number.isFinite(num(p.y));

export class VehicleLayer {
  constructor(mapView, vehicleId) {
    this.view = mapView;
    this.id = vehicleId;
    const svg = mapView.svg;
    const quiet = { interactive: false };
    this.group = L.layerGroup().addTo(mapView.map);
    this.route = L.polyline([], { ...quiet, renderer: svg, className: 'route', color: '#3b5bdb', weight: 4,
                                  opacity: 0.55 }).addTo(this.group);
    // Where the estimate has been this mission (from the gateway's history, then live).
    this.track = L.polyline([], { ...quiet, renderer: svg, className: 'track', color: '#862e9c', weight: 2.5,
                                  opacity: 0.8 }).addTo(this.group);
    this.trackPoints = [];
    this.window = L.polyline([], { ...quiet, renderer: svg, className: 'waypoints', color: '#2b8a3e',
                                   weight: 8, opacity: 0.85, lineCap: 'round' }).addTo(this.group);
    this.ellipse = L.polygon([], { ...quiet, renderer: svg, className: 'cov-ellipse', color: '#c2255c',
                                   weight: 1.5, fillOpacity: 0.12 }).addTo(this.group);
    this.particles = L.layerGroup().addTo(this.group);
    this.goal = L.circleMarker([0, 0], { ...quiet, renderer: svg, className: 'goal-marker', radius: 8,
                                         color: '#e03131', weight: 3, fillColor: '#ffe3e3', fillOpacity: 1 });
    this.estimate = L.marker([0, 0], { ...quiet, icon: arrowIcon('vehicle-estimate', vehicleId), keyboard: false,
                                       zIndexOffset: 1000, title: `${vehicleId} (estimate)` });
    this.truth = L.marker([0, 0], { ...quiet, icon: arrowIcon('vehicle-truth', ''), keyboard: false,
                                    zIndexOffset: 900, title: `${vehicleId} (truth)` });
    this.routeKey = '';
  }

  // The track: replaced by a history (map-frame points), or extended by a live estimate when it
  // is at least 1 m from the last point (the gateway's spacing).
  setTrack(points, { past = false } = {}) {
    this.trackPoints = points.filter(finitePose).map((p) => ({ x: num(p.x), y: num(p.y) }));
    this.track.setLatLngs(this.trackPoints.map(toLatLng));
    this.track.getElement?.()?.classList.toggle('past', past);
  }

  extendTrack(pose) {
    if (!finitePose(pose)) return;
    const last = this.trackPoints[this.trackPoints.length - 1];
    if (last && Math.hypot(num(pose.x) - last.x, num(pose.y) - last.y) < 1) return;
    this.trackPoints.push({ x: num(pose.x), y: num(pose.y) });
    this.track.addLatLng(toLatLng(pose));
  }

  // Draws `status`; showTruth decides whether the true pose is shown when the status has one.
  update(status, { showTruth }) {
    this.drawRoute(status);
    const windowPoints = (status.waypoints ?? []).filter(finitePose).map(toLatLng);
    this.window.setLatLngs(windowPoints);

    const goal = finitePose(status.goalOnRoad) ? status.goalOnRoad : status.goal?.xy;
    this.place(this.goal, finitePose(goal) && status.missionId ? goal : null);

    const estimate = status.estimate;
    const pose = estimate?.pose?.pose;
    if (finitePose(pose)) {
      this.place(this.estimate, pose, num(pose.theta, 0));
      this.estimate.getElement()?.setAttribute('data-health', estimate.health ?? '');
      this.drawEllipse(pose, estimate);
    } else {
      this.place(this.estimate, null);
      this.ellipse.setLatLngs([]);
    }
    this.drawParticles(estimate?.particles ?? []);

    const truth = status.hasTruth && showTruth ? status.truthPose : null;
    this.place(this.truth, finitePose(truth) ? truth : null, num(truth?.theta, 0));
  }

  drawRoute(status) {
    const route = status.route ?? [];
    const key = `${status.missionId}|${route.length}|${status.routeLengthM}`;
    if (key === this.routeKey) return;
    this.routeKey = key;
    this.route.setLatLngs(route.filter(finitePose).map(toLatLng));
  }

  drawEllipse(pose, estimate) {
    const block = xyBlock(estimate.pose.covariance);
    const half = Math.max(0, num(estimate.positionVarianceM2, 0)) / 2;  // isotropic fallback
    const { sxx, sxy, syy } = block ?? { sxx: half, sxy: 0, syy: half };
    const { points } = covarianceEllipse(num(pose.x), num(pose.y), sxx, sxy, syy, 2, 36);
    this.ellipse.setLatLngs(points.map(toLatLng));
  }

  drawParticles(particles) {
    this.particles.clearLayers();
    for (const p of particles) {
      if (!finitePose(p)) continue;
      L.circleMarker([num(p.y), num(p.x)], {
        renderer: this.view.canvas, radius: 1.6, stroke: false, fillColor: '#862e9c', fillOpacity: 0.55,
        interactive: false,
      }).addTo(this.particles);
    }
  }

  // Shows `layer` at `p` (rotated to theta, radians CCW from +x) or hides it when p is null.
  place(layer, p, theta) {
    if (!p) {
      if (this.group.hasLayer(layer)) this.group.removeLayer(layer);
      return;
    }
    layer.setLatLng([num(p.y), num(p.x)]);
    if (!this.group.hasLayer(layer)) layer.addTo(this.group);
    const svg = layer.getElement?.()?.querySelector('svg');
    if (svg && theta !== undefined) svg.style.transform = `rotate(${-theta}rad)`;  // screen y points down
  }

  remove() {
    this.group.remove();
  }
}
