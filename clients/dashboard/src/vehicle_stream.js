// One vehicle's MissionStatus stream (Server-Sent Events, `event: status`). EventSource retries
// by itself after a dropped connection, but gives up for good on an HTTP error (401, 404, 5xx):
// then this reopens it with a backoff, so a restarted gateway is picked up again.

export class VehicleStream {
  // onStatus(status), onState('open'|'retrying'|'closed', detail).
  constructor(url, { onStatus, onState, maxBackoffMs = 15000 }) {
    this.url = url;
    this.onStatus = onStatus;
    this.onState = onState;
    this.maxBackoffMs = maxBackoffMs;
    this.failures = 0;
    this.source = null;
    this.timer = null;
    this.closed = false;
  }

  open() {
    if (this.closed) return;
    const source = new EventSource(this.url);
    this.source = source;
    source.onopen = () => {
      this.failures = 0;
      this.onState('open');
    };
    source.addEventListener('status', (event) => {
      let status;
      try {
        status = JSON.parse(event.data);
      } catch {
        this.onState('open', 'a status message was not JSON (ignored)');
        return;
      }
      this.onStatus(status);
    });
    source.onerror = () => {
      if (source.readyState === EventSource.CONNECTING) {
        this.onState('retrying', 'the stream dropped; reconnecting');
        return;
      }
      source.close();
      const waitMs = Math.min(this.maxBackoffMs, 1000 * 2 ** this.failures);
      this.failures += 1;
      this.onState('retrying', `the stream was refused; reopening in ${Math.round(waitMs / 1000)} s`);
      this.timer = setTimeout(() => this.open(), waitMs);
    };
  }

  close() {
    this.closed = true;
    clearTimeout(this.timer);
    if (this.source) this.source.close();
    this.onState('closed');
  }
}
