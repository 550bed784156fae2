// The side panel's view of the selected vehicle's latest MissionStatus.
import { distance } from './geometry.js';
import { enumName, fmt, num } from './util.js';

const FIELDS = ['mission-state', 'mission-id', 'reason', 'health', 'spread', 'speed', 'remaining',
                'driven', 'truth-error', 'goal-description', 'goal-backend', 'tick', 'stream'];

export class StatusPanel {
  constructor(root) {
    this.root = root;
    this.cells = Object.fromEntries(FIELDS.map((f) => [f, root.querySelector(`[data-testid="${f}"]`)]));
  }

  set(field, text, className) {
    const cell = this.cells[field];
    if (!cell) return;
    cell.textContent = text;
    if (className !== undefined) cell.className = className;
  }

  setStream(text, className = '') {
    this.set('stream', text, `value ${className}`);
  }

  // goal: the GoalRecord this dashboard submitted for the status's mission, if any.
  render(status, goal) {
    if (!status) {
      for (const f of FIELDS) if (f !== 'stream') this.set(f, '–');
      return;
    }
    const state = enumName(status.state, 'MISSION_STATE_') || 'UNKNOWN';
    this.set('mission-state', state, `value state state-${state.toLowerCase()}`);
    this.set('mission-id', status.missionId || 'none');
    const reason = [status.safeStop ? 'holding a controlled stop' : '', status.reason].filter(Boolean).join(': ');
    // Red only for trouble (a controlled stop, a failed mission), not for "stopped 0.3 m from the goal".
    const trouble = status.safeStop || String(status.state ?? '').endsWith('FAILED');
    this.set('reason', reason || '–', `value ${reason && trouble ? 'reason-active' : ''}`);

    const estimate = status.estimate;
    const health = estimate?.health ? enumName(estimate.health, 'LOCALIZATION_HEALTH_') : 'NO ESTIMATE';
    this.set('health', health, `value health health-${health.toLowerCase().replace(/\s+/g, '-')}`);
    const { sd, error } = spreadAndError(status);
    const headingDeg = (num(estimate?.headingSdRad) * 180) / Math.PI;
    this.set('spread', estimate ? `${fmt(sd, 2)} m · heading ${fmt(headingDeg, 1)}°` : '–');

    const speed = num(status.speedMS ?? status.speedMs);
    this.set('speed', `${fmt(speed, 1)} m/s (${fmt(speed * 3.6, 0)} km/h)`);
    this.set('remaining', `${fmt(num(status.remainingM), 0)} m of ${fmt(num(status.routeLengthM), 0)} m`);
    const after = num(status.localizedAfterM);
    this.set('driven', `${fmt(num(status.distanceM), 0)} m` + (after >= 0 ? ` · localized after ${fmt(after, 0)} m` : ''));

    this.set('truth-error', status.hasTruth ? `${fmt(error, 2)} m` : 'no truth in the stream');

    const sameMission = goal && goal.missionId && goal.missionId === status.missionId;
    const description = status.goal?.description || (sameMission ? goal.resolution?.description : '');
    this.set('goal-description', description || '–');
    this.set('goal-backend', sameMission ? goal.resolution?.backend || '–' : '–');
    this.set('tick', `${status.tick ?? '–'} · t = ${fmt(num(status.timeS), 1)} s`);
  }
}

// sqrt(positionVarianceM2) and the estimate's distance to the truth (NaN without truth).
export function spreadAndError(status) {
  const estimate = status.estimate;
  const sd = Math.sqrt(Math.max(0, num(estimate?.positionVarianceM2)));
  const pose = estimate?.pose?.pose;
  const error = status.hasTruth && pose && status.truthPose
    ? distance({ x: num(pose.x), y: num(pose.y) }, { x: num(status.truthPose.x), y: num(status.truthPose.y) })
    : NaN;
  return { sd, error };
}
