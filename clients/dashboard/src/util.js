// Small DOM and timing helpers shared by the views.

// el('div', {class: 'x', 'data-testid': 'y', onclick: f}, ['text', child]) -> HTMLElement.
export function el(tag, attrs = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith('on') && typeof value === 'function') node.addEventListener(key.slice(2), value);
    else if (key === 'text') node.textContent = value;
    else node.setAttribute(key, value === true ? '' : String(value));
  }
  for (const child of [].concat(children)) {
    if (child === null || child === undefined || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

export const byTestId = (id) => document.querySelector(`[data-testid="${id}"]`);

// Calls fn at most once per `ms`, always with the latest arguments (trailing call guaranteed).
export function throttle(fn, ms) {
  let timer = null;
  let last = 0;
  let pending = null;
  return (...args) => {
    pending = args;
    if (timer) return;
    const wait = Math.max(0, last + ms - Date.now());
    timer = setTimeout(() => {
      timer = null;
      last = Date.now();
      const a = pending;
      pending = null;
      fn(...a);
    }, wait);
  };
}

// A number for a person: fixed digits, '–' when missing or not finite.
export function fmt(value, digits = 1) {
  const v = typeof value === 'string' ? Number(value) : value;
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

// Protobuf JSON prints NaN/Infinity as strings and uint64 as strings; this reads either.
export function num(value, fallback = NaN) {
  if (value === undefined || value === null || value === '') return fallback;
  const v = Number(value);
  return Number.isNaN(v) ? fallback : v;
}

// "MISSION_STATE_DRIVING" -> "DRIVING"; "LANDMARK_SOURCE_OSM" -> "OSM".
export function enumName(value, prefix) {
  if (!value) return '';
  return value.startsWith(prefix) ? value.slice(prefix.length) : value;
}
