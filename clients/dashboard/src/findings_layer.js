// The audit findings on the map, in the map frame like the landmarks (CRS.Simple, [y, x]): one
// marker per finding at its positionMap, drawn by kind (shape, colour and letter: see
// FINDING_KINDS), its evidence on hover and a popup built by the caller; a misplaced landmark
// also gets a dashed arrow to its proposed position. A finding without positionMap (no map
// loaded) is not drawn. A ring marks the proposed position.
import L from 'leaflet';
import { arrowHead, evidenceLines, findingTag, kindInfo } from './findings.js';
import { toLatLng } from './geometry.js';
import { el } from './util.js';

const SHAPES = {
  circle: '<circle r="9"/>',
  diamond: '<path d="M0 -10.5 L10.5 0 L0 10.5 L-10.5 0 Z"/>',
  square: '<rect x="-8.5" y="-8.5" width="17" height="17" rx="2"/>',
  triangle: '<path d="M0 -10.5 L10.5 8.5 L-10.5 8.5 Z"/>',
};
const ARROW_PX = 12;  // the arrowhead's length on screen

// The kind's mark as SVG markup (our own constants only: no finding text goes into it).
export function findingIconSvg(kind, size = 22) {
  const info = kindInfo(kind);
  const textY = info.shape === 'triangle' ? 3.5 : 0.5;
  return `<svg viewBox="-11 -11 22 22" width="${size}" height="${size}" aria-hidden="true">`
    + `<g fill="${info.color}" stroke="#1f2933" stroke-width="1.2">${SHAPES[info.shape]}</g>`
    + `<text y="${textY}" text-anchor="middle" dominant-baseline="central">${info.letter}</text></svg>`;
}

function icon(kind) {
  const cls = kindInfo(kind).query.replace(/_/g, '-') || 'unknown';
  return L.divIcon({ className: `finding-marker finding-${cls}`, iconSize: [22, 22], iconAnchor: [11, 11],
                     html: findingIconSvg(kind) });
}

// Evidence for the tooltip: text nodes only (tags come from cars and operators).
const tooltipContent = (f) => el('div', { class: 'finding-tip' },
                                 evidenceLines(f).map((line, k) => el('div', { class: k === 0 ? 'tip-title' : '', text: line })));

export class FindingsLayer {
  constructor(mapView) {
    this.view = mapView;
    this.group = L.layerGroup().addTo(mapView.map);
    this.visible = true;
    this.entries = new Map();  // finding id -> {key, finding, marker, arrow: {line, head} | null}
    mapView.map.on('zoomend', () => this.restyleArrows());
  }

  // Draws `findings` (read by readFinding); popup(finding) -> HTMLElement, built when a marker
  // opens. A finding drawn before keeps its marker: unchanged, as it is; changed (its evidence
  // grew, its position moved), updated in place, so a popup an operator has open stays open (the
  // next opening shows the new evidence). Returns the number drawn.
  setFindings(findings, popup) {
    const wanted = new Map(findings.filter((f) => f.positionMap).map((f) => [f.id, f]));
    for (const id of [...this.entries.keys()]) if (!wanted.has(id)) this.remove(id);
    for (const [id, f] of wanted) {
      const entry = this.entries.get(id);
      if (!entry) this.add(f, popup);
      else if (entry.key !== JSON.stringify(f)) this.update(entry, f);
    }
    return this.entries.size;
  }

  add(f, popup) {
    const info = kindInfo(f.kind);
    const marker = L.marker(toLatLng(f.positionMap), { icon: icon(f.kind), riseOnHover: true, zIndexOffset: 500 });
    marker.bindTooltip(tooltipContent(f), { direction: 'top', offset: [0, -12], className: 'finding-tooltip' });
    const entry = { key: JSON.stringify(f), finding: f, marker, arrow: null };
    marker.bindPopup(() => popup(entry.finding), { minWidth: 250, className: 'finding-popup-wrap' });
    // Leaflet makes a new element each time the marker is added: mark it then.
    marker.on('add', () => {
      const node = marker.getElement();
      if (!node) return;
      node.setAttribute('data-testid', 'finding-marker');
      node.setAttribute('data-id', f.id);
      node.setAttribute('data-kind', f.kind);
      node.setAttribute('aria-label', `${info.label}: ${findingTag(entry.finding) || 'no tag'}`);
    });
    entry.arrow = this.addArrow(f);
    marker.addTo(this.group);
    this.entries.set(f.id, entry);
  }

  // The same finding (same id, so the same kind and landmark) with new evidence or positions.
  update(entry, f) {
    entry.key = JSON.stringify(f);
    entry.finding = f;
    entry.marker.setLatLng(toLatLng(f.positionMap));
    entry.marker.setTooltipContent(tooltipContent(f));
    entry.marker.getElement()?.setAttribute('aria-label', `${kindInfo(f.kind).label}: ${findingTag(f) || 'no tag'}`);
    this.removeArrow(entry);
    entry.arrow = this.addArrow(f);
  }

  // A misplaced landmark's dashed arrow to its proposed position (null for the other kinds).
  addArrow(f) {
    if (f.kind !== 'LIKELY_MISPLACED' || !f.proposedPositionMap) return null;
    const quiet = { interactive: false, renderer: this.view.svg, color: kindInfo(f.kind).color };
    const line = L.polyline([toLatLng(f.positionMap), toLatLng(f.proposedPositionMap)],
                            { ...quiet, className: 'finding-move', weight: 2.5, dashArray: '6 4' });
    const head = L.polygon([], { ...quiet, className: 'finding-move-head', weight: 1, fillOpacity: 0.9 });
    const target = L.circleMarker(toLatLng(f.proposedPositionMap),
                                  { ...quiet, className: 'finding-proposed', radius: 6, weight: 2, fill: false });
    line.on('add', () => line.getElement()?.setAttribute('data-id', f.id));
    const arrow = { line, head, target, from: f.positionMap, to: f.proposedPositionMap };
    for (const layer of [line, head, target]) layer.addTo(this.group);
    this.drawHead(arrow);
    return arrow;
  }

  removeArrow(entry) {
    if (entry.arrow) for (const layer of [entry.arrow.line, entry.arrow.head, entry.arrow.target]) this.group.removeLayer(layer);
    entry.arrow = null;
  }

  drawHead(arrow) {
    const metersPerPx = 2 ** -this.view.map.getZoom();
    const points = arrowHead(arrow.from, arrow.to, ARROW_PX * metersPerPx);
    arrow.head.setLatLngs(points ? points.map(toLatLng) : []);
  }

  restyleArrows() {
    for (const { arrow } of this.entries.values()) if (arrow) this.drawHead(arrow);
  }

  remove(id) {
    const entry = this.entries.get(id);
    if (!entry) return;
    entry.marker.closePopup();
    this.group.removeLayer(entry.marker);
    this.removeArrow(entry);
    this.entries.delete(id);
  }

  clear() {
    for (const id of [...this.entries.keys()]) this.remove(id);
  }

  setVisible(visible) {
    this.visible = visible;
    if (visible) this.group.addTo(this.view.map);
    else this.group.remove();
  }

  // Centers the finding and opens its popup (the layer is shown first).
  open(id) {
    const entry = this.entries.get(id);
    if (!entry) return;
    if (!this.visible) this.setVisible(true);
    this.view.map.setView(entry.marker.getLatLng(), Math.max(this.view.map.getZoom(), 1));
    entry.marker.openPopup();
  }
}
