// The WebSocket stream (docs/PROTOCOL.md, "Stream"): the hello, numbered inputs stamped with the
// client's clock, frames split into their JSON header and image, and reconnection with
// exponential backoff. Each (re)connection sends the hello that `makeHello` builds from the
// client's own state, so a server that restarts gets the view back as the user left it.

const BACKOFF_FIRST_MS = 500;
const BACKOFF_MAX_MS = 10000;

// Close codes after which retrying the same hello cannot help.
const POLICY = 1008; // wrong token, unknown dataset
const TOO_BIG = 1009;

export class Stream {
  // handlers: onReady(msg), onFrame(header, blob, bytes), onText(msg),
  //           onState({state: "connecting"|"open"|"retrying"|"refused", ...})
  constructor(url, makeHello, handlers) {
    this.url = url;
    this.makeHello = makeHello;
    this.handlers = handlers;
    this.ws = null;
    this.seq = 0;          // the client's input numbers, increasing across reconnections
    this.attempt = 0;
    this.retryTimer = 0;
    this.stopped = true;
    this.helloSent = false; // on this connection
  }

  start() {
    this.stopped = false;
    this.attempt = 0;
    this.open();
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.retryTimer);
    if (this.ws) {
      const ws = this.ws;
      this.ws = null;
      ws.close(1000, "client closed");
    }
  }

  // Restarts with a fresh hello now (after a new token, or a different dataset on refusal).
  restart() {
    this.stop();
    this.start();
  }

  // True once this connection's hello is sent: the server reads what follows after the hello, so
  // an edit made while the ready is on its way is not lost (the hello was built before it).
  get isOpen() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN && this.helloSent;
  }

  // Sends an input message; it gets the next seq and the client's time, which the frames that
  // answer it echo (for the input-to-frame latency). Dropped while disconnected: the hello of the
  // next connection carries the whole state.
  send(message) {
    if (!this.isOpen) return false;
    this.ws.send(JSON.stringify({ ...message, seq: ++this.seq, time: performance.now() }));
    return true;
  }

  // Interaction start/end are not inputs of their own: no seq, so they do not count as a view.
  sendInteraction(state) {
    if (this.isOpen) this.ws.send(JSON.stringify({ type: "interaction", state }));
  }

  open() {
    clearTimeout(this.retryTimer);
    this.helloSent = false;
    this.handlers.onState({ state: "connecting", attempt: this.attempt });
    const ws = new WebSocket(this.url);
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onopen = () => {
      if (this.ws !== ws) return;
      const hello = { ...this.makeHello(), type: "hello", seq: ++this.seq, time: performance.now() };
      ws.send(JSON.stringify(hello));
      this.helloSent = true;
    };
    ws.onmessage = (event) => {
      if (this.ws !== ws) return;
      if (typeof event.data === "string") return this.onText(event.data);
      this.onBinary(event.data);
    };
    ws.onclose = (event) => {
      if (this.ws !== ws) return;
      this.ws = null;
      this.helloSent = false;
      if (this.stopped) return;
      if (event.code === POLICY || event.code === TOO_BIG) {
        this.handlers.onState({ state: "refused", code: event.code, reason: event.reason });
        return;
      }
      this.scheduleRetry(event);
    };
  }

  scheduleRetry(event) {
    const delay = Math.min(BACKOFF_MAX_MS, BACKOFF_FIRST_MS * 2 ** this.attempt) *
                  (0.8 + 0.4 * Math.random()); // jitter: many viewers do not retry in step
    this.attempt += 1;
    this.handlers.onState({
      state: "retrying", attempt: this.attempt, delayMs: delay,
      code: event.code, reason: event.reason,
    });
    this.retryTimer = setTimeout(() => this.open(), delay);
  }

  onText(text) {
    let message;
    try {
      message = JSON.parse(text);
    } catch {
      return; // the server only sends JSON; a garbled message is not worth a crash
    }
    if (message.type === "ready") {
      this.attempt = 0;
      this.handlers.onState({ state: "open" });
      this.handlers.onReady(message);
      return;
    }
    this.handlers.onText(message);
  }

  onBinary(buffer) {
    if (buffer.byteLength < 4) return;
    const headerBytes = new DataView(buffer).getUint32(0);
    if (4 + headerBytes > buffer.byteLength) return;
    let header;
    try {
      header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, headerBytes)));
    } catch {
      return;
    }
    const type = header.format === "png" ? "image/png" : "image/jpeg";
    const blob = new Blob([new Uint8Array(buffer, 4 + headerBytes)], { type });
    this.handlers.onFrame(header, blob, buffer.byteLength);
  }
}
