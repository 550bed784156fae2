// Operator actions on landmarks: annotate (click the map, type a tag, save -> POST /v1/landmarks),
// and each marker's popup: rename (PATCH), delete (DELETE), and "drive here" (a rider action too).
// The gateway decides who may edit; a 403 is explained, and tells us the token is a rider's.
import L from 'leaflet';
import { el, enumName, fmt } from './util.js';

export const PERMISSION_MESSAGE = 'this token may not edit landmarks (operator role needed)';
const MAX_TAG = 64;

// A tag as the person meant it: trimmed, inner whitespace collapsed; an error sentence or null.
export function checkTag(raw) {
  const tag = String(raw ?? '').trim().replace(/\s+/g, ' ');
  if (!tag) return { tag, problem: 'type a tag first (1-3 words, e.g. "bench")' };
  if (tag.length > MAX_TAG) return { tag, problem: `a tag has at most ${MAX_TAG} characters (this one has ${tag.length})` };
  return { tag, problem: null };
}

export class OperatorTools {
  // say(text, kind), reload(addedLandmark?) reloads the landmark list, learnRole(role),
  // drive(landmark) submits a goal to it.
  constructor({ api, mapView, say, reload, learnRole, drive }) {
    Object.assign(this, { api, view: mapView, say, reload, learnRole, drive });
  }

  explain(error, doing) {
    if (error.httpStatus === 403) {
      this.learnRole('rider');
      this.say(PERMISSION_MESSAGE, 'error');
    } else {
      this.say(`${doing}: ${error.message}`, 'error');
    }
  }

  // Opens the small "new landmark" form at a map point {x, y} (meters).
  beginAnnotate({ x, y }) {
    const input = el('input', { 'data-testid': 'tag-input', class: 'tag-input', placeholder: 'tag, e.g. "bench"',
                                maxlength: MAX_TAG * 2, autocomplete: 'off', spellcheck: 'false' });
    const save = el('button', { 'data-testid': 'tag-save', type: 'submit', text: 'save' });
    const form = el('form', { class: 'annotate-form', onsubmit: (event) => {
      event.preventDefault();
      this.create(x, y, input.value, save);
    } }, [
      el('div', { class: 'popup-title', text: 'new landmark' }),
      el('div', { class: 'popup-meta', text: `x ${fmt(x, 1)} m, y ${fmt(y, 1)} m` }),
      el('div', { class: 'row' }, [input, save]),
    ]);
    L.popup({ closeOnClick: false, minWidth: 230, className: 'annotate-popup' })
      .setLatLng([y, x]).setContent(form).openOn(this.view.map);
    input.focus();
  }

  async create(x, y, raw, button) {
    const { tag, problem } = checkTag(raw);
    if (problem) return this.say(problem, 'error');
    button.disabled = true;
    try {
      const landmark = await this.api.createLandmark(x, y, tag);
      this.learnRole('operator');
      this.view.closePopup();
      this.say(`saved landmark "${landmark.tag}" (${landmark.id})`, 'ok');
      await this.reload(landmark);
    } catch (e) {
      this.explain(e, 'the landmark was not saved');
    } finally {
      button.disabled = false;
    }
  }

  async rename(landmark, raw) {
    const { tag, problem } = checkTag(raw);
    if (problem) return this.say(problem, 'error');
    if (tag === landmark.tag) return this.say('the tag is unchanged', 'info');
    try {
      const updated = await this.api.renameLandmark(landmark.id, tag);
      this.learnRole('operator');
      this.view.closePopup();
      this.say(`renamed "${landmark.tag}" to "${updated.tag}"`, 'ok');
      await this.reload();
    } catch (e) {
      this.explain(e, 'the landmark was not renamed');
    }
  }

  async remove(landmark) {
    try {
      await this.api.deleteLandmark(landmark.id);
      this.learnRole('operator');
      this.view.closePopup();
      this.say(`deleted landmark "${landmark.tag}" (${landmark.id})`, 'ok');
      await this.reload();
    } catch (e) {
      this.explain(e, 'the landmark was not deleted');
    }
  }

  // The marker popup's content (built when it opens).
  popupFor(landmark) {
    const p = landmark.positionMap ?? {};
    const tagInput = el('input', { value: landmark.tag, 'data-testid': 'popup-tag', maxlength: MAX_TAG * 2 });
    const del = el('button', { class: 'danger', 'data-testid': 'popup-delete', type: 'button', text: 'delete' });
    del.addEventListener('click', () => {
      if (del.dataset.armed) return this.remove(landmark);
      del.dataset.armed = '1';
      del.textContent = 'click again to delete';
    });
    return el('div', { class: 'landmark-popup' }, [
      el('div', { class: 'popup-title', text: landmark.tag }),
      el('div', { class: 'popup-meta',
                  text: `${landmark.id} · ${enumName(landmark.source, 'LANDMARK_SOURCE_') || 'unknown'}`
                    + ` · rev ${landmark.revision ?? '–'} · (${fmt(p.x, 0)}, ${fmt(p.y, 0)}) m` }),
      el('button', { type: 'button', 'data-testid': 'popup-drive', text: 'drive here',
                     onclick: () => this.drive(landmark) }),
      el('form', { class: 'row', onsubmit: (event) => {
        event.preventDefault();
        this.rename(landmark, tagInput.value);
      } }, [tagInput, el('button', { type: 'submit', 'data-testid': 'popup-rename', text: 'rename' })]),
      del,
    ]);
  }
}
