// The stream canvas: its size in device pixels (the viewport the server renders at), and the
// frames drawn on it. Frames are decoded off the main thread with createImageBitmap; one decode
// runs at a time and a newer frame replaces the one waiting, so the newest frame always wins and
// a slow decoder never builds a queue.

// The largest frame asked for: a 4K screen at devicePixelRatio 2 would ask the server for 33
// megapixels per frame; ParaView and vtk.js cap the remote image the same way.
const MAX_PIXELS = 1920 * 1200;

export class FrameView {
  // onDrawn(header, latencyMs) runs after each frame is on screen; onResize([w, h]) when the
  // device-pixel size of the canvas changes.
  constructor(canvas, { onDrawn, onResize }) {
    this.canvas = canvas;
    this.context = canvas.getContext("2d");
    this.onDrawn = onDrawn;
    this.onResize = onResize;
    this.maxSide = 4096;
    this.lastSeq = -1;       // the newest frame drawn (per connection: reset on ready)
    this.generation = 0;     // counts connections, so a decode of the old one is not drawn
    this.frames = 0;
    this.decoding = false;
    this.pending = null;     // the newest frame waiting for the decoder
    this.image = null;       // the last bitmap, redrawn when the canvas is resized
    this.mirrored = false;   // drawn flipped left-right (a left-handed scanner frame)
    this.size = [0, 0];
    new ResizeObserver(() => this.measure()).observe(canvas);
    window.addEventListener("resize", () => this.measure());
    this.measure();
  }

  // The viewport in device pixels, capped in area and side (the aspect ratio is kept).
  viewport() {
    return this.size.slice();
  }

  setMaxSide(side) {
    this.maxSide = Math.max(1, side | 0);
    this.measure();
  }

  // A new connection numbers its frames from 1 again; what the old one left is dropped.
  resetSequence() {
    this.lastSeq = -1;
    this.pending = null;
    this.generation += 1;
  }

  measure() {
    const rect = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    let w = Math.max(1, rect.width * dpr), h = Math.max(1, rect.height * dpr);
    const scale = Math.min(1, Math.sqrt(MAX_PIXELS / (w * h)), this.maxSide / w, this.maxSide / h);
    w = Math.max(1, Math.round(w * scale));
    h = Math.max(1, Math.round(h * scale));
    if (w === this.size[0] && h === this.size[1]) return;
    this.size = [w, h];
    this.canvas.width = w;
    this.canvas.height = h;
    if (this.image) this.paint(this.image); // a resize clears the canvas
    this.onResize?.(this.viewport());
  }

  // A frame from the stream: decoded when the decoder is free, else kept as the one waiting.
  push(header, blob) {
    if (header.seq <= this.lastSeq) return;
    this.pending = { header, blob, generation: this.generation };
    if (!this.decoding) this.decodeNext();
  }

  async decodeNext() {
    const frame = this.pending;
    this.pending = null;
    if (!frame) return;
    this.decoding = true;
    try {
      const bitmap = await createImageBitmap(frame.blob);
      if (frame.generation === this.generation && frame.header.seq > this.lastSeq)
        this.draw(frame.header, bitmap);
      else bitmap.close();
    } catch {
      // A frame the browser cannot decode is skipped; the next one replaces it.
    } finally {
      this.decoding = false;
      if (this.pending) this.decodeNext();
    }
  }

  draw(header, bitmap) {
    this.lastSeq = header.seq;
    if (this.image) this.image.close();
    this.image = bitmap;
    this.paint(bitmap);
    this.frames += 1;
    const d = this.canvas.dataset;
    d.frames = String(this.frames);
    d.seq = String(header.seq);
    d.input = String(header.input);
    d.kind = header.kind;
    d.final = String(header.final === true);
    d.method = header.method ?? "";
    d.width = String(header.width);
    d.height = String(header.height);
    const latency = typeof header.clientTime === "number" ? performance.now() - header.clientTime
                                                          : null;
    this.onDrawn?.(header, latency);
  }

  // Interactive frames at a resolution scale below 1 are smaller than the canvas: scaled up.
  // A left-handed scanner frame is drawn mirrored (see setMirrored).
  paint(bitmap) {
    const g = this.context;
    g.imageSmoothingEnabled = true;
    if (this.mirrored) g.setTransform(-1, 0, 0, 1, this.canvas.width, 0);
    g.drawImage(bitmap, 0, 0, this.canvas.width, this.canvas.height);
    g.setTransform(1, 0, 0, 1, 0, 0);
  }

  // The server renders in the volume's own (right-handed) frame; when the scanner frame is
  // left-handed (directions with determinant < 0, as many NIfTI files are) that picture is the
  // patient's mirror image, and no camera turns it round: the frame is drawn flipped left-right
  // instead, and the camera controls flip their horizontal motion to match.
  setMirrored(mirrored) {
    if (this.mirrored === mirrored) return;
    this.mirrored = mirrored;
    if (this.image) this.paint(this.image);
  }
}
