// The landmark audit for operators: the open findings (GET /v1/findings) on the map and in the
// side panel, and each finding's Accept / Reject (POST /v1/findings/{id}:accept|:reject).
//
// Operator role only, and the role is not in the API: the list is asked for once the token is
// accepted (unless it is known to be a rider's), and its answer says which it is. 200: an
// operator's; the panel and the layer appear. 403: a rider's; nothing appears, nothing is said
// and nothing is asked again until the token changes. 404 (a gateway without the audit) is the
// same, silently, and so is 401 (the page says so where the token is checked). Other failures
// keep what is shown and wait for the next refresh.
import { acceptEffect, byConfidence, decisionMessage, evidenceLines, findingTag, kindInfo, FINDING_KINDS,
         readFinding } from './findings.js';
import { findingIconSvg } from './findings_layer.js';
import { el } from './util.js';

export const DECIDE_PERMISSION_MESSAGE = 'this token may not decide findings (operator role needed)';
const LIST_MAX = 50;  // the side panel lists the most confident ones; the map shows all
const STOPPED = ['denied', 'unavailable', 'rejected'];  // nothing is asked again until reset()

const badge = (kind) => {
  const node = el('span', { class: 'finding-badge' });
  node.innerHTML = findingIconSvg(kind, 16);  // our own markup (findings_layer.js), no finding text
  return node;
};

export class AuditTools {
  // layer: a FindingsLayer; say(text, kind); learnRole(role); reloadLandmarks() -> Promise;
  // ui: {panel, count, list, toggle, legend} elements; refreshMs: the list is asked for again this
  // long after each answer while it is shown (one request at a time).
  constructor({ api, layer, say, learnRole, reloadLandmarks, ui, refreshMs = 30000 }) {
    Object.assign(this, { api, layer, say, learnRole, reloadLandmarks, ui, refreshMs });
    // status: idle | loading | shown | denied (a rider) | unavailable (no audit) | rejected (401)
    // | error; requests: GET /v1/findings sent; open: findings listed; drawn: on the map.
    this.state = { status: 'idle', requests: 0, open: 0, drawn: 0, detail: '' };
    this.findings = [];
    this.decided = new Set();  // ids decided from this page: never shown again
    this.generation = 0;  // answers for an earlier token are dropped
    this.inFlight = null;
    this.timer = null;
    this.ui.toggle.addEventListener('change', () => this.layer.setVisible(this.ui.toggle.checked));
    this.ui.legend.replaceChildren(...Object.entries(FINDING_KINDS).map(([kind, info]) => el('span', {}, [
      badge(kind), info.label])));
    this.hide();
  }

  // The token changed: forget everything; load() asks again.
  reset() {
    this.generation += 1;
    clearTimeout(this.timer);
    this.inFlight = null;
    this.decided.clear();
    this.findings = [];
    Object.assign(this.state, { status: 'idle', requests: 0, open: 0, drawn: 0, detail: '' });
    this.hide();
  }

  // The page learned the token's role some other way (an edit refused, a role header).
  roleChanged(role) {
    if (role !== 'rider') return;
    clearTimeout(this.timer);
    this.state.status = 'denied';
    this.hide();
  }

  hide() {
    this.ui.panel.hidden = true;
    this.layer.clear();
    this.layer.setVisible(false);
  }

  // Asks for the open findings and draws them. Resolves when the answer is in (or at once when
  // there is nothing to ask); never throws.
  load() {
    if (STOPPED.includes(this.state.status)) return Promise.resolve();
    if (!this.inFlight) {
      const request = this.fetch().finally(() => { if (this.inFlight === request) this.inFlight = null; });
      this.inFlight = request;
    }
    return this.inFlight;
  }

  async fetch() {
    const generation = this.generation;
    clearTimeout(this.timer);
    if (this.state.status !== 'shown') this.state.status = 'loading';
    this.state.requests += 1;
    let answer;
    try {
      answer = await this.api.findings();
    } catch (e) {
      if (generation !== this.generation) return;
      const stop = { 401: 'rejected', 403: 'denied', 404: 'unavailable' }[e.httpStatus];
      if (stop) {
        if (e.httpStatus === 403) this.learnRole('rider');
        this.state.status = stop;
        this.state.detail = e.message;
        this.hide();
        return;
      }
      this.state.status = this.state.status === 'shown' ? 'shown' : 'error';
      this.state.detail = e.message;
      this.ui.count.title = `the findings did not refresh: ${e.message}`;
      this.schedule();
      return;
    }
    if (generation !== this.generation) return;
    this.learnRole('operator');
    this.findings = (answer.findings ?? []).map(readFinding)
      .filter((f) => f.status === 'OPEN' && !this.decided.has(f.id)).sort(byConfidence);
    this.state.status = 'shown';
    this.state.detail = '';
    this.ui.count.title = '';
    this.render();
    this.schedule();
  }

  // A list asked for after this call (not one already on its way).
  async reload() {
    await this.inFlight;
    await this.load();
  }

  schedule() {
    clearTimeout(this.timer);
    if (this.refreshMs > 0) this.timer = setTimeout(() => this.load(), this.refreshMs);
  }

  render() {
    this.ui.panel.hidden = false;
    this.layer.setVisible(this.ui.toggle.checked);
    const drawn = this.layer.setFindings(this.findings, (f) => this.popupFor(f));
    Object.assign(this.state, { open: this.findings.length, drawn });
    const off = this.findings.length - drawn;
    this.ui.count.textContent = `(${this.findings.length}${off > 0 ? `, ${off} not on the map` : ''})`;
    const items = this.findings.slice(0, LIST_MAX).map((f) => el('li', {}, [el('button', {
      type: 'button', class: 'link finding-item', 'data-testid': 'finding-item', 'data-id': f.id,
      title: evidenceLines(f).join('\n'), disabled: !f.positionMap, onclick: () => this.open(f.id),
    }, [badge(f.kind), `${kindInfo(f.kind).label} "${findingTag(f)}" `,
        el('span', { class: 'score', text: `${Math.round(f.confidence * 100)}%` })])]));
    if (this.findings.length > LIST_MAX) {
      items.push(el('li', { class: 'note', text: `and ${this.findings.length - LIST_MAX} more on the map` }));
    }
    if (!this.findings.length) items.push(el('li', { class: 'note', text: 'no open findings' }));
    this.ui.list.replaceChildren(...items);
  }

  open(id) {
    this.ui.toggle.checked = true;
    this.layer.open(id);
  }

  // A finding that is no longer open: off the map and the list.
  drop(id) {
    this.decided.add(id);
    this.findings = this.findings.filter((f) => f.id !== id);
    this.layer.remove(id);
    this.render();
  }

  async decide(f, verb, buttons) {
    for (const b of buttons) b.disabled = true;
    this.say(`${verb === 'accept' ? 'accepting' : 'rejecting'} ${kindInfo(f.kind).label} "${findingTag(f)}"…`, 'info');
    try {
      const decided = await (verb === 'accept' ? this.api.acceptFinding(f.id) : this.api.rejectFinding(f.id));
      this.learnRole('operator');
      this.drop(f.id);
      this.say(decisionMessage(f, decided, verb), 'ok');
      // An accept changed the landmark store; another finding may have changed with it.
      if (verb === 'accept') {
        await this.reloadLandmarks().catch((e) => this.say(`the landmark list did not reload: ${e.message}`, 'error'));
      }
      await this.reload();
    } catch (e) {
      if (e.httpStatus === 409 || e.httpStatus === 404) {
        this.drop(f.id);
        this.say(`${e.httpStatus === 409 ? 'already decided' : 'no longer listed'}: ${e.message}`, 'info');
        await this.reloadLandmarks().catch(() => {});  // someone else's accept may have changed them
        await this.reload();
      } else if (e.httpStatus === 403) {
        this.learnRole('rider');
        this.say(DECIDE_PERMISSION_MESSAGE, 'error');
      } else {
        this.say(`the finding was not ${verb === 'accept' ? 'accepted' : 'rejected'}: ${e.message}`, 'error');
      }
    } finally {
      for (const b of buttons) b.disabled = false;
    }
  }

  // A marker's popup: the evidence, what an accept would change, and the two decisions.
  popupFor(f) {
    const accept = el('button', { type: 'button', class: 'accept', 'data-testid': 'finding-accept', text: 'accept' });
    const reject = el('button', { type: 'button', class: 'danger', 'data-testid': 'finding-reject', text: 'reject' });
    accept.addEventListener('click', () => this.decide(f, 'accept', [accept, reject]));
    reject.addEventListener('click', () => this.decide(f, 'reject', [accept, reject]));
    const [title, ...evidence] = evidenceLines(f);
    return el('div', { class: 'finding-popup', 'data-testid': 'finding-popup', 'data-id': f.id }, [
      el('div', { class: 'popup-title' }, [badge(f.kind), title]),
      ...evidence.map((line) => el('div', { class: 'finding-evidence', text: line })),
      el('div', { class: 'popup-meta', text: `${f.id}${f.landmarkId ? ` · landmark ${f.landmarkId}` : ''}` }),
      el('div', { class: 'finding-effect', 'data-testid': 'finding-effect', text: `accept ${acceptEffect(f)}` }),
      el('div', { class: 'row' }, [accept, reject]),
    ]);
  }
}
