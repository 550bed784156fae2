// Unit tests of the pure helpers (no browser): the covariance ellipse, the covariance's xy block,
// polyline midpoints, and protobuf-JSON number reading.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { covarianceEllipse, polylineMidpoint, xyBlock } from '../src/geometry.js';
import { enumName, num } from '../src/util.js';

const close = (a, b, eps = 1e-9) => assert.ok(Math.abs(a - b) < eps, `${a} != ${b}`);

test('an axis-aligned covariance gives 2-sigma radii along x and y', () => {
  const e = covarianceEllipse(10, 20, 4, 0, 1, 2, 36);
  close(e.major, 4);  // 2 * sqrt(4)
  close(e.minor, 2);  // 2 * sqrt(1)
  close(e.angle, 0);
  assert.equal(e.points.length, 36);
  close(e.points[0].x, 14);
  close(e.points[0].y, 20);
  close(e.points[9].x, 10);  // a quarter turn: the minor axis
  close(e.points[9].y, 22);
});

test('a correlated covariance tilts the major axis by 45 degrees', () => {
  const e = covarianceEllipse(0, 0, 2, 1, 2, 1, 4);  // eigenvalues 3 and 1
  close(e.major, Math.sqrt(3));
  close(e.minor, 1);
  close(e.angle, Math.PI / 4);
  close(e.points[0].x, Math.sqrt(3) / Math.SQRT2);
  close(e.points[0].y, Math.sqrt(3) / Math.SQRT2);
});

test('round-off below zero is clamped, not NaN', () => {
  const e = covarianceEllipse(0, 0, 1, 1, 1 - 1e-12, 2, 8);
  assert.ok(e.points.every((p) => Number.isFinite(p.x) && Number.isFinite(p.y)));
  close(e.minor, 0, 1e-5);
});

test('the xy block comes from a row-major 3x3 and is null when missing', () => {
  assert.deepEqual(xyBlock([4, 0.5, 0.1, 0.5, 9, 0.2, 0.1, 0.2, 0.01]), { sxx: 4, sxy: 0.5, syy: 9 });
  assert.equal(xyBlock([]), null);
  assert.equal(xyBlock(undefined), null);
  assert.equal(xyBlock(['NaN', 0, 0, 0, 1]), null);
});

test('the midpoint is by arc length', () => {
  assert.deepEqual(polylineMidpoint([{ x: 0, y: 0 }, { x: 10, y: 0 }, { x: 10, y: 30 }]), { x: 10, y: 10 });
  assert.equal(polylineMidpoint([]), null);
});

test('protobuf JSON numbers and enums read as a person expects', () => {
  assert.equal(num('42'), 42);
  assert.ok(Number.isNaN(num('NaN')));
  assert.equal(num(undefined, -1), -1);
  assert.equal(enumName('MISSION_STATE_DRIVING', 'MISSION_STATE_'), 'DRIVING');
  assert.equal(enumName('', 'X_'), '');
});
