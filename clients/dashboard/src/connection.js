// Watches the gateway through GET /v1/healthz: every `pollMs` while it answers, and with a backoff
// of 1, 2, 4, 8, 15 s while it does not, counting the wait down for the person.

export class ConnectionMonitor {
  // onChange({state: 'connecting'|'connected'|'unreachable', retryInS, detail}).
  constructor(api, { onChange, pollMs = 5000, backoffMs = [1000, 2000, 4000, 8000, 15000] }) {
    this.api = api;
    this.onChange = onChange;
    this.pollMs = pollMs;
    this.backoffMs = backoffMs;
    this.failures = 0;
    this.state = 'connecting';
    this.timer = null;
    this.ticker = null;
    this.inFlight = false;
  }

  start() {
    this.onChange({ state: this.state });
    this.check();
  }

  // Checks now (an API call just failed to get an answer), unless a check is under way.
  async check() {
    if (this.inFlight) return;
    this.inFlight = true;
    clearTimeout(this.timer);
    clearInterval(this.ticker);
    let detail = '';
    let ok = false;
    try {
      const health = await this.api.healthz();
      ok = health.status === 'SERVING';
      if (!ok) detail = `the gateway says ${health.status || 'nothing'}`;
    } catch (e) {
      detail = e.message;
    }
    this.inFlight = false;
    if (ok) {
      this.failures = 0;
      this.state = 'connected';
      this.onChange({ state: 'connected' });
      this.timer = setTimeout(() => this.check(), this.pollMs);
      return;
    }
    const waitMs = this.backoffMs[Math.min(this.failures, this.backoffMs.length - 1)];
    this.failures += 1;
    this.state = 'unreachable';
    const due = Date.now() + waitMs;
    const report = () => this.onChange({ state: 'unreachable', detail,
                                         retryInS: Math.max(0, Math.ceil((due - Date.now()) / 1000)) });
    report();
    this.ticker = setInterval(report, 1000);
    this.timer = setTimeout(() => this.check(), waitMs);
  }
}
