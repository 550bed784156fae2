// Rider actions: a sentence (POST /v1/goals, or :resolve for a preview), a map click ("go here",
// {x, y}), or a chosen candidate ({landmarkId}); and the resolution shown as the gateway gave it:
// description, backend, chosen landmark, candidates with scores, note.
import { el, enumName, fmt, num } from './util.js';

export class RiderTools {
  // vehicle() -> the selected vehicle id; onGoal(record|null, resolution) after each answer.
  constructor({ api, say, vehicle, result, onGoal }) {
    Object.assign(this, { api, say, vehicle, result, onGoal });
    this.lastText = '';
  }

  async submitText(text, { preview = false } = {}) {
    const sentence = String(text ?? '').trim();
    if (!sentence) return this.say('type where to go first, e.g. "take me somewhere I can sit"', 'error');
    this.lastText = sentence;
    return this.send({ text: sentence }, preview);
  }

  submitPoint({ x, y }) {
    return this.send({ x, y }, false);
  }

  submitLandmark(landmark) {
    const request = { landmarkId: landmark.id };
    if (this.lastText) request.text = this.lastText;
    return this.send(request, false);
  }

  async send(request, preview) {
    const vehicleId = this.vehicle();
    const body = vehicleId ? { ...request, vehicleId } : request;
    this.say(preview ? 'resolving…' : 'submitting the goal…', 'info');
    try {
      if (preview) {
        const resolution = await this.api.resolveGoal(body);
        this.render(resolution, null);
        this.say('resolved (nothing was started)', 'ok');
        this.onGoal(null, resolution);
        return resolution;
      }
      const record = await this.api.submitGoal(body);
      this.render(record.resolution ?? {}, record);
      if (record.state === 'GOAL_STATE_NEEDS_CHOICE') {
        this.say('the goal is ambiguous: choose one of the candidates', 'info');
      } else {
        const on = record.vehicleId || vehicleId || 'the default vehicle';
        this.say(`mission ${record.missionId || '(no id)'} started on ${on}`, 'ok');
      }
      this.onGoal(record, record.resolution ?? {});
      return record;
    } catch (e) {
      this.say(`goal not accepted: ${e.message}`, 'error');
      return null;
    }
  }

  render(resolution, record) {
    const chosen = resolution.landmark?.landmark;
    const state = record ? enumName(record.state, 'GOAL_STATE_') : 'PREVIEW';
    const rows = [
      ['state', state + (record?.missionId ? ` · mission ${record.missionId}` : ''), 'resolution-state'],
      ['description', resolution.description || '–', 'resolution-description'],
      ['backend', [resolution.backend, resolution.rule].filter(Boolean).join(' · ') || '–', 'resolution-backend'],
      ['landmark', chosen ? `${chosen.tag} (score ${fmt(num(resolution.landmark.score), 2)}`
        + `${num(resolution.landmark.routeM) >= 0 ? `, route ${fmt(num(resolution.landmark.routeM), 0)} m` : ''})` : '–',
        'resolution-landmark'],
      ['goal on road', resolution.goalOnRoad ? `(${fmt(resolution.goalOnRoad.x, 1)}, ${fmt(resolution.goalOnRoad.y, 1)}) m`
        + ` · snapped ${fmt(num(resolution.goalSnapM), 1)} m` : '–', 'resolution-goal'],
    ];
    const candidates = (resolution.candidates ?? []).map((c) => el('button', {
      type: 'button', class: `candidate${c.landmark?.id === chosen?.id ? ' chosen' : ''}`, 'data-testid': 'candidate',
      'data-landmark-id': c.landmark?.id, title: c.landmark?.id,
      onclick: () => this.submitLandmark(c.landmark),
    }, [`${c.landmark?.tag ?? '?'} `, el('span', { class: 'score', text: fmt(num(c.score), 2) }),
        num(c.routeM) >= 0 ? el('span', { class: 'route', text: ` ${fmt(num(c.routeM), 0)} m` }) : null]));
    // replaceChildren would print a null child as the text "null": drop the absent parts.
    this.result.replaceChildren(...[
      el('dl', { class: 'kv' },
         rows.flatMap(([k, v, id]) => [el('dt', { text: k }), el('dd', { text: v, 'data-testid': id })])),
      resolution.note ? el('p', { class: `note${resolution.ambiguous ? ' ambiguous' : ''}`,
                                  'data-testid': 'resolution-note', text: resolution.note }) : null,
      candidates.length ? el('div', { class: 'candidates', 'data-testid': 'candidates' },
                             [el('div', { class: 'label', text: 'candidates (click to go there)' }), ...candidates]) : null,
    ].filter(Boolean));
  }
}
