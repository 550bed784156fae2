// The gateway's REST API (/v1/, same origin): bearer token on every call but healthz, and the
// {"error": {code, status, message}} body of a failure turned into an ApiError whose message is
// the gateway's own sentence for the person.
import { decisionPath, findingsQuery } from './findings.js';

export class ApiError extends Error {
  // httpStatus 0 = no answer at all (gateway down, network, timeout).
  constructor(httpStatus, status, message) {
    super(message);
    this.httpStatus = httpStatus;
    this.status = status;
  }

  get unreachable() {
    return this.httpStatus === 0;
  }
}

// Landmark ids may hold '/' ("node/123"); the gateway's route allows it, so keep the slashes.
const idPath = (id) => String(id).split('/').map(encodeURIComponent).join('/');

export class Api {
  // token(): the current bearer token. onUnreachable(): called when a request got no answer.
  // onRole(role): called with the X-Altpilot-Role response header when the gateway sends one.
  constructor({ base = '/v1', token, onUnreachable = () => {}, onRole = () => {}, timeoutMs = 15000 }) {
    this.base = base;
    this.token = token;
    this.onUnreachable = onUnreachable;
    this.onRole = onRole;
    this.timeoutMs = timeoutMs;
  }

  async request(method, path, { body, query, auth = true, timeoutMs = this.timeoutMs } = {}) {
    const url = new URL(this.base + path, window.location.origin);
    for (const [k, v] of Object.entries(query ?? {})) if (v !== undefined) url.searchParams.set(k, v);
    const headers = { Accept: 'application/json' };
    if (auth) headers.Authorization = `Bearer ${this.token()}`;
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    const abort = new AbortController();
    const timer = setTimeout(() => abort.abort(), timeoutMs);
    let res;
    let text;
    try {
      res = await fetch(url, { method, headers, signal: abort.signal, cache: 'no-store',
                               body: body === undefined ? undefined : JSON.stringify(body) });
      text = await res.text();
    } catch (e) {
      this.onUnreachable();
      const why = e.name === 'AbortError' ? `no answer in ${timeoutMs / 1000} s` : e.message;
      throw new ApiError(0, 'UNAVAILABLE', `gateway unreachable (${why})`);
    } finally {
      clearTimeout(timer);
    }
    const role = res.headers.get('X-Altpilot-Role');
    if (role) this.onRole(role);
    let data = null;
    try {
      data = text ? JSON.parse(text) : {};
    } catch {
      data = null;
    }
    if (!res.ok) {
      const err = data?.error;
      const fallback = (text ?? '').trim().slice(0, 200) || res.statusText || 'no message';
      throw new ApiError(res.status, err?.status ?? `HTTP_${res.status}`,
                         err?.message || `HTTP ${res.status}: ${fallback}`);
    }
    if (data === null) throw new ApiError(res.status, 'INTERNAL', `${path}: the answer is not JSON`);
    return data;
  }

  healthz() { return this.request('GET', '/healthz', { auth: false, timeoutMs: 4000 }); }
  mapInfo() { return this.request('GET', '/map'); }
  roads() { return this.request('GET', '/map/roads', { timeoutMs: 60000 }); }
  vehicles() { return this.request('GET', '/vehicles'); }
  history(vehicleId, missionId = '') {
    return this.request('GET', `/vehicles/${encodeURIComponent(vehicleId)}/history`,
                        { query: missionId ? { mission: missionId } : undefined });
  }
  landmarks(limit) { return this.request('GET', '/landmarks', { query: { limit } }); }
  search(q, k = 10) { return this.request('GET', '/landmarks:search', { query: { q, k } }); }
  createLandmark(x, y, tag) { return this.request('POST', '/landmarks', { body: { positionMap: { x, y }, tag } }); }
  renameLandmark(id, tag) {
    return this.request('PATCH', `/landmarks/${idPath(id)}`, { body: { tag, updateMask: ['tag'] } });
  }
  deleteLandmark(id) { return this.request('DELETE', `/landmarks/${idPath(id)}`); }
  // The landmark audit (operator role; a rider's token gets 403). findings({bbox, kinds,
  // includeResolved}): see findingsQuery; answers {findings: [Finding]}. accept/reject answer the
  // Finding as decided; 409 when it was decided before, 404 when the id is unknown.
  findings(options = {}) { return this.request('GET', '/findings', { query: findingsQuery(options) }); }
  acceptFinding(id) { return this.request('POST', decisionPath(id, 'accept')); }
  rejectFinding(id) { return this.request('POST', decisionPath(id, 'reject')); }
  resolveGoal(request) { return this.request('POST', '/goals:resolve', { body: request }); }
  submitGoal(request) { return this.request('POST', '/goals', { body: request }); }

  // EventSource cannot send headers, so the SSE stream takes the token as a query parameter.
  eventsUrl(vehicleId) {
    const url = new URL(`${this.base}/vehicles/${encodeURIComponent(vehicleId)}/events`, window.location.origin);
    url.searchParams.set('access_token', this.token());
    return url.toString();
  }
}
