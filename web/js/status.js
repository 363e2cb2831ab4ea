// The status line: frames per second, input-to-frame latency, the levels and τ of the frame on
// screen, whether it is moving, refining or FINAL, the stream's kB/s, and the volume's dims and
// spacing. Rates are over the last second, so they fall to zero when nothing comes.

const WINDOW_MS = 1000;

export class StatusLine {
  constructor(root) {
    this.root = root;
    this.el = (id) => root.querySelector(`#${id}`);
    this.drawn = [];     // times of frames drawn in the last second
    this.received = [];  // [time, bytes] of messages received in the last second
    setInterval(() => this.refreshRates(), 500);
  }

  // The connection's state when no frame says more: connecting, disconnected, error.
  setConnection(state, text) {
    this.root.dataset.state = state;
    this.el("status-state").textContent = text ?? state;
  }

  setVolume(volume) {
    const dims = volume.dims.join(" × ");
    const spacing = volume.spacing.map((s) => +s.toFixed(3)).join(" × ");
    this.el("status-volume").textContent = `${dims} voxels, ${spacing} mm`;
  }

  // A message of `bytes` came in (frames and text alike count towards kB/s).
  bytes(bytes) {
    this.received.push([performance.now(), bytes]);
  }

  frame(header, latencyMs) {
    const now = performance.now();
    this.drawn.push(now);
    const state = header.final ? "final" : header.kind === "refine" ? "refining" : "interactive";
    this.root.dataset.state = state;
    this.el("status-state").textContent = header.final ? "FINAL" : state;
    if (latencyMs !== null && Number.isFinite(latencyMs) && latencyMs >= 0) {
      this.el("status-latency").textContent = `${Math.round(latencyMs)} ms latency`;
    }
    const [lo, hi] = Array.isArray(header.levels) ? header.levels : [0, 0];
    this.el("status-level").textContent = lo === hi ? `level ${lo}` : `levels ${lo}–${hi}`;
    this.el("status-tau").textContent = `τ ${+Number(header.tau).toFixed(2)}`;
    this.root.title = header.complete === false
      ? "some bricks were drawn from coarser levels" + (header.problem ? `: ${header.problem}` : "")
      : "";
    this.refreshRates();
  }

  refreshRates() {
    const since = performance.now() - WINDOW_MS;
    while (this.drawn.length && this.drawn[0] < since) this.drawn.shift();
    while (this.received.length && this.received[0][0] < since) this.received.shift();
    const bytes = this.received.reduce((sum, [, b]) => sum + b, 0);
    this.el("status-fps").textContent = `${this.drawn.length} fps`;
    this.el("status-rate").textContent = `${(bytes / 1024).toFixed(0)} kB/s`;
  }
}
