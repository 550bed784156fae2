// The map: Leaflet with CRS.Simple, so one map unit is one meter of the map frame and a LatLng is
// [y, x]. Roads and landmarks are SVG paths (in the DOM, one per edge / landmark); the particle
// cloud uses the canvas renderer (vehicle_layer.js).
import L from 'leaflet';
import { toLatLng } from './geometry.js';
import { el } from './util.js';

const MAJOR = new Set(['motorway', 'trunk', 'primary', 'secondary', 'tertiary',
                       'motorway_link', 'trunk_link', 'primary_link', 'secondary_link']);
const SOURCE_COLORS = { LANDMARK_SOURCE_OSM: '#1c64b4', LANDMARK_SOURCE_USER: '#d9480f', LANDMARK_SOURCE_FLEET: '#2b8a3e',
                        LANDMARK_SOURCE_AUDIT: '#1098ad' };

export class MapView {
  // onClick({x, y}) for a click on the map itself (not on a marker).
  constructor(container, { onClick }) {
    this.map = L.map(container, {
      crs: L.CRS.Simple, minZoom: -6, maxZoom: 6, zoomSnap: 0.25, zoomDelta: 0.5,
      attributionControl: false, boxZoom: true,
    }).setView([0, 0], 0);
    this.svg = L.svg({ padding: 0.3 });
    this.canvas = L.canvas({ padding: 0.3 });
    this.map.addLayer(this.svg);
    L.control.scale({ imperial: false, maxWidth: 160 }).addTo(this.map);
    this.roadLayer = L.layerGroup().addTo(this.map);
    this.landmarkLayer = L.layerGroup().addTo(this.map);
    this.hitLayer = L.layerGroup().addTo(this.map);
    this.roads = [];
    this.markers = new Map();  // landmark id -> circleMarker
    this.map.on('click', (e) => onClick({ x: e.latlng.lng, y: e.latlng.lat }));
    this.map.on('zoomend', () => this.restyleRoads());
  }

  fitBox(box) {
    const min = box?.min ?? {};
    const max = box?.max ?? {};
    if (![min.x, min.y, max.x, max.y].every(Number.isFinite) || max.x <= min.x || max.y <= min.y) return false;
    this.map.fitBounds([[min.y, min.x], [max.y, max.x]], { padding: [12, 12] });
    return true;
  }

  fitRoads() {
    if (this.roads.length === 0) return;
    const bounds = L.latLngBounds([]);
    for (const { line } of this.roads) bounds.extend(line.getBounds());
    this.map.fitBounds(bounds, { padding: [12, 12] });
  }

  // Road width in pixels at the current zoom (2^zoom pixels per meter), kept legible.
  roadWeight(edge) {
    const widthM = Number(edge.widthM) > 0 ? Number(edge.widthM) : 6;
    return Math.min(28, Math.max(MAJOR.has(edge.highway) ? 2.5 : 1.5, widthM * 2 ** this.map.getZoom()));
  }

  setRoads(network) {
    this.roadLayer.clearLayers();
    this.roads = [];
    for (const edge of network.edges ?? []) {
      if (!edge.polyline || edge.polyline.length < 2) continue;
      const line = L.polyline(edge.polyline.map(toLatLng), {
        renderer: this.svg, className: `road ${MAJOR.has(edge.highway) ? 'road-major' : 'road-minor'}`,
        color: MAJOR.has(edge.highway) ? '#f0b44c' : '#ffffff', weight: this.roadWeight(edge),
        opacity: 1, lineCap: 'round', lineJoin: 'round', interactive: false,
      });
      line.addTo(this.roadLayer);
      line.getElement()?.setAttribute('data-edge-id', edge.id);
      this.roads.push({ edge, line });
    }
    return this.roads.length;
  }

  restyleRoads() {
    for (const { edge, line } of this.roads) line.setStyle({ weight: this.roadWeight(edge) });
  }

  // popup(landmark) -> HTMLElement, built lazily when a marker is opened.
  setLandmarks(landmarks, popup) {
    this.landmarkLayer.clearLayers();
    this.markers.clear();
    for (const landmark of landmarks) {
      const p = landmark.positionMap;
      if (!p || !Number.isFinite(p.x) || !Number.isFinite(p.y)) continue;
      const marker = L.circleMarker(toLatLng(p), {
        renderer: this.svg, className: 'landmark', radius: 5, weight: 1.5, color: '#ffffff',
        fillColor: SOURCE_COLORS[landmark.source] ?? '#6b46c1', fillOpacity: 0.95,
      });
      // Tags come from anyone who can write landmarks: text nodes, never HTML (a string is innerHTML).
      marker.bindTooltip(el('span', { text: landmark.tag }), { direction: 'top', offset: [0, -4] });
      marker.bindPopup(() => popup(landmark), { minWidth: 220 });
      marker.addTo(this.landmarkLayer);
      const node = marker.getElement();
      if (node) {
        node.setAttribute('data-tag', landmark.tag);
        node.setAttribute('data-id', landmark.id);
        node.setAttribute('aria-label', `landmark: ${landmark.tag}`);
      }
      this.markers.set(landmark.id, marker);
    }
    return this.markers.size;
  }

  // Rings and permanent labels on the given landmarks, and the view moved to show them.
  highlight(landmarks, { pan = true } = {}) {
    this.hitLayer.clearLayers();
    const points = [];
    for (const landmark of landmarks) {
      const p = landmark.positionMap;
      if (!p) continue;
      L.circleMarker(toLatLng(p), {
        renderer: this.svg, className: 'landmark-hit', radius: 11, weight: 3, color: '#e8590c',
        fill: false, interactive: false,
      }).bindTooltip(el('span', { text: landmark.tag }), { permanent: true, direction: 'right', offset: [10, 0],
                                      className: 'hit-label' }).addTo(this.hitLayer);
      points.push(toLatLng(p));
    }
    if (!pan || points.length === 0) return;
    if (points.length === 1) this.map.setView(points[0], Math.max(this.map.getZoom(), 1));
    else this.map.fitBounds(points, { padding: [60, 60], maxZoom: 2 });
  }

  clearHighlight() {
    this.hitLayer.clearLayers();
  }

  openLandmark(id) {
    this.markers.get(id)?.openPopup();
  }

  closePopup() {
    this.map.closePopup();
  }

  setCursor(mode) {
    this.map.getContainer().classList.toggle('picking', mode !== 'none');
  }
}
