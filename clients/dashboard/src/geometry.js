// Pure geometry on the map frame (meters, x east, y north). Leaflet's CRS.Simple takes [lat, lng],
// which here is [y, x].

export const toLatLng = (p) => [p.y, p.x];

// The n-sigma ellipse of a 2x2 position covariance [[sxx, sxy], [sxy, syy]] (m^2) centered at
// (cx, cy), as `points` map-frame vertices. Eigen-decomposition of the symmetric block:
//   lambda = (sxx + syy)/2 +- sqrt(((sxx - syy)/2)^2 + sxy^2),  major axis at 0.5 atan2(2 sxy, sxx - syy).
// Negative eigenvalues (round-off) are clamped to 0.
export function covarianceEllipse(cx, cy, sxx, sxy, syy, nSigma = 2, points = 36) {
  const mean = (sxx + syy) / 2;
  const root = Math.sqrt(((sxx - syy) / 2) ** 2 + sxy ** 2);
  const major = nSigma * Math.sqrt(Math.max(0, mean + root));
  const minor = nSigma * Math.sqrt(Math.max(0, mean - root));
  const angle = 0.5 * Math.atan2(2 * sxy, sxx - syy);
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const out = [];
  for (let i = 0; i < points; i++) {
    const t = (2 * Math.PI * i) / points;
    const u = major * Math.cos(t);
    const v = minor * Math.sin(t);
    out.push({ x: cx + c * u - s * v, y: cy + s * u + c * v });
  }
  return { points: out, major, minor, angle };
}

// The xy block of a row-major 3x3 covariance over (x, y, theta); null when it is not there.
export function xyBlock(covariance) {
  if (!Array.isArray(covariance) || covariance.length < 5) return null;
  const [sxx, sxy, , , syy] = covariance.map(Number);
  if (![sxx, sxy, syy].every(Number.isFinite)) return null;
  return { sxx, sxy, syy };
}

// Midpoint (by arc length) of a polyline of {x, y}.
export function polylineMidpoint(points) {
  if (!points || points.length === 0) return null;
  const lengths = [];
  let total = 0;
  for (let i = 1; i < points.length; i++) {
    const d = Math.hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    lengths.push(d);
    total += d;
  }
  let remaining = total / 2;
  for (let i = 1; i < points.length; i++) {
    const d = lengths[i - 1];
    if (remaining <= d && d > 0) {
      const f = remaining / d;
      return {
        x: points[i - 1].x + f * (points[i].x - points[i - 1].x),
        y: points[i - 1].y + f * (points[i].y - points[i - 1].y),
      };
    }
    remaining -= d;
  }
  return { ...points[points.length - 1] };
}

export const distance = (a, b) => Math.hypot(a.x - b.x, a.y - b.y);
