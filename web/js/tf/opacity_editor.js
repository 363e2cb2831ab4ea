// The opacity-curve editor: a canvas showing the data's histogram (log scale) behind the
// piecewise-linear opacity curve and its point handles, with the colour map as a strip under
// the plot. x is the value across the data's range (real units), y the opacity 0..1.
//
// Pointer Events, so mouse, pen and touch behave alike (tf.css gives the canvas
// touch-action: none): press on a point and drag to move it, kept between its neighbours so the
// curve stays sorted; press on empty space to add a point there at that opacity (and drag it on);
// double-click / double-tap, right-click / long-press on a point deletes it; Delete or Backspace
// deletes the selected point, the arrow keys nudge it (Shift: 10x). Never fewer than 2 points.
//
// Test hook: after every redraw canvas.dataset.points holds each point's centre in CSS pixels
// from the canvas's top-left ([[x, y], ...]), canvas.dataset.selected the selected index or "".

import { MAX_POINTS, sampleColor } from "./colormaps.js";

// The model's canonical numbers, so that state survives a URL exactly: values to 6 significant
// digits, opacities to 4 decimals. Both are idempotent.
export const roundValue = (v) => Number(v.toPrecision(6)) || 0; // also turns -0 into 0
export const roundOpacity = (a) => Math.round(Math.min(1, Math.max(0, a)) * 1e4) / 1e4 || 0;

const MARGIN = { left: 8, right: 8, top: 10, bottom: 32 }; // CSS px around the plot
const STRIP_GAP = 4, STRIP_HEIGHT = 8; // the colour strip under the plot
const HANDLE_RADIUS = 4.5;
const HIT_RADIUS = { mouse: 8, pen: 10, touch: 16 };
const DOUBLE_PRESS_MS = 400;
const FONT = "11px system-ui, sans-serif";

export class OpacityEditor {
  // callbacks: onChange(points) on every edit (points is the editor's own array: copy it to keep
  // it), onInteraction("start" | "end") around a drag, onNotice(text) for a refused edit.
  constructor(canvas, { onChange, onInteraction, onNotice }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.callbacks = { onChange, onInteraction, onNotice };
    this.domain = { lo: 0, hi: 1, unit: "" };
    this.histogram = null; // normalized log heights 0..1 per bin, or null
    this.colors = [[0, 1, 1, 1]];
    this.points = [[0, 0], [1, 1]];
    this.window = null; // {lo, hi}: window/level's bounds, marked on the plot
    this.selected = -1;
    this.drag = null; // {pointerId, index, rect} while a point is dragged
    this.lastPress = null; // {point, time}: for double-click / double-tap on the same point
    this.size = { width: 0, height: 0, ratio: 1 }; // CSS px and devicePixelRatio
    this.background = document.createElement("canvas"); // histogram, grid, strip, axis labels
    this.fill = null; // the colour gradient under the curve

    canvas.addEventListener("pointerdown", (e) => this.pointerDown(e));
    canvas.addEventListener("pointermove", (e) => this.pointerMove(e));
    canvas.addEventListener("pointerup", (e) => this.pointerEnd(e));
    canvas.addEventListener("pointercancel", (e) => this.pointerEnd(e));
    canvas.addEventListener("lostpointercapture", (e) => this.pointerEnd(e));
    canvas.addEventListener("contextmenu", (e) => this.contextMenu(e));
    canvas.addEventListener("keydown", (e) => this.keyDown(e));
    new ResizeObserver(() => this.resize()).observe(canvas);
  }

  setDomain(lo, hi, unit) {
    this.domain = { lo, hi, unit };
    this.rebuild();
  }

  // counts: the histogram's bins over the domain, or null.
  setHistogram(counts) {
    const logs = Array.isArray(counts)
      ? counts.map((c) => (typeof c === "number" && c > 0 && Number.isFinite(c) ? Math.log1p(c) : 0))
      : [];
    const max = logs.reduce((m, v) => Math.max(m, v), 0);
    this.histogram = max > 0 ? logs.map((v) => v / max) : null;
    this.rebuild();
  }

  // points: [[x, r, g, b], ...] in real units, sorted, at least one.
  setColors(points) {
    this.colors = points;
    this.rebuild();
  }

  // points: [[x, a], ...] in real units, sorted, at least 2. The editor works on a copy.
  setPoints(points) {
    this.points = points.map((p) => [p[0], p[1]]);
    if (this.selected >= this.points.length) this.selected = -1;
    if (this.drag) {
      // new points from outside (a preset, a dataset) end the drag: its point is gone
      this.drag = null;
      this.callbacks.onInteraction("end");
    }
    this.redraw();
  }

  setWindow(lo, hi) {
    this.window = { lo, hi };
    this.redraw();
  }

  // ---- geometry ----

  plot() {
    const { width, height } = this.size;
    return {
      left: MARGIN.left,
      top: MARGIN.top,
      width: Math.max(1, width - MARGIN.left - MARGIN.right),
      height: Math.max(1, height - MARGIN.top - MARGIN.bottom),
    };
  }

  toPixel(x, a, plot) {
    const { lo, hi } = this.domain;
    return [plot.left + ((x - lo) / (hi - lo)) * plot.width, plot.top + (1 - a) * plot.height];
  }

  fromPixel(px, py, plot) {
    const { lo, hi } = this.domain;
    const t = Math.min(1, Math.max(0, (px - plot.left) / plot.width));
    return [roundValue(lo + t * (hi - lo)), roundOpacity(1 - (py - plot.top) / plot.height)];
  }

  local(e, rect = this.canvas.getBoundingClientRect()) {
    return [e.clientX - rect.left, e.clientY - rect.top];
  }

  // The index of the point nearest to (px, py) within the hit radius, or -1.
  hitTest(px, py, pointerType) {
    const plot = this.plot();
    const radius = HIT_RADIUS[pointerType] || HIT_RADIUS.mouse;
    let best = -1, bestDistance = radius * radius;
    for (let i = 0; i < this.points.length; i++) {
      const [cx, cy] = this.toPixel(this.points[i][0], this.points[i][1], plot);
      const d = (cx - px) ** 2 + (cy - py) ** 2;
      if (d <= bestDistance) {
        best = i;
        bestDistance = d;
      }
    }
    return best;
  }

  // ---- edits ----

  emit() {
    this.callbacks.onChange(this.points);
  }

  insert(x, a) {
    if (this.points.length >= MAX_POINTS) {
      this.callbacks.onNotice(`A curve has at most ${MAX_POINTS} points`);
      return -1;
    }
    let i = this.points.findIndex((p) => p[0] > x);
    if (i < 0) i = this.points.length;
    this.points.splice(i, 0, [x, a]);
    return i;
  }

  remove(i) {
    if (this.points.length <= 2) {
      this.callbacks.onNotice("A curve keeps at least 2 points");
      return;
    }
    this.points.splice(i, 1);
    this.selected = -1;
    this.emit();
    this.redraw();
  }

  // Moves point i to (x, a), kept between its neighbours and inside the domain.
  move(i, x, a) {
    const p = this.points;
    const lower = Math.max(this.domain.lo, i > 0 ? p[i - 1][0] : -Infinity);
    const upper = Math.min(this.domain.hi, i < p.length - 1 ? p[i + 1][0] : Infinity);
    if (lower <= upper) p[i][0] = Math.min(upper, Math.max(lower, x));
    p[i][1] = roundOpacity(a);
    this.emit();
    this.redraw();
  }

  // ---- input ----

  pointerDown(e) {
    if (e.button !== 0 || this.drag) return;
    e.preventDefault(); // no text selection or focus jump; focus is given below
    this.canvas.focus({ preventScroll: true });
    const rect = this.canvas.getBoundingClientRect();
    const [px, py] = this.local(e, rect);
    const hit = this.hitTest(px, py, e.pointerType);
    const last = this.lastPress;
    if (hit >= 0 && last && last.point === this.points[hit] && e.timeStamp - last.time < DOUBLE_PRESS_MS) {
      this.lastPress = null;
      this.remove(hit);
      return;
    }
    const index = hit >= 0 ? hit : this.insert(...this.fromPixel(px, py, this.plot()));
    if (index < 0) return;
    this.selected = index;
    this.lastPress = { point: this.points[index], time: e.timeStamp };
    this.drag = { pointerId: e.pointerId, index, rect };
    try {
      this.canvas.setPointerCapture(e.pointerId); // keeps the drag when the pointer leaves
    } catch {
      // a pointer already gone (or a synthetic event's) cannot be captured: drag without
    }
    this.callbacks.onInteraction("start");
    if (hit < 0) this.emit(); // the added point is an edit of its own
    this.redraw();
  }

  pointerMove(e) {
    if (!this.drag) {
      const hit = this.hitTest(...this.local(e), e.pointerType);
      const cursor = hit >= 0 ? "grab" : "crosshair";
      if (this.canvas.style.cursor !== cursor) this.canvas.style.cursor = cursor;
      return;
    }
    if (e.pointerId !== this.drag.pointerId) return;
    this.lastPress = null; // a press that dragged is not half of a double-click
    const [px, py] = this.local(e, this.drag.rect);
    this.move(this.drag.index, ...this.fromPixel(px, py, this.plot()));
  }

  pointerEnd(e) {
    if (!this.drag || e.pointerId !== this.drag.pointerId) return;
    this.drag = null;
    this.callbacks.onInteraction("end");
    this.redraw();
  }

  // Right-click, or a long press on touch screens.
  contextMenu(e) {
    e.preventDefault();
    const hit = this.hitTest(...this.local(e), e.pointerType || "mouse");
    if (this.drag) this.pointerEnd({ pointerId: this.drag.pointerId });
    if (hit >= 0) this.remove(hit);
  }

  keyDown(e) {
    const i = this.selected;
    if (i < 0 || this.drag) return;
    const [x, a] = this.points[i];
    const step = e.shiftKey ? 10 : 1;
    const dx = ((this.domain.hi - this.domain.lo) / this.plot().width) * step; // one pixel
    const moves = {
      ArrowLeft: [x - dx, a],
      ArrowRight: [x + dx, a],
      ArrowUp: [x, a + 0.01 * step],
      ArrowDown: [x, a - 0.01 * step],
    };
    if (e.key === "Delete" || e.key === "Backspace") this.remove(i);
    else if (moves[e.key]) this.move(i, roundValue(moves[e.key][0]), moves[e.key][1]);
    else return;
    e.preventDefault();
  }

  // ---- drawing ----

  // Fits the canvas's pixels to its CSS size and the screen's pixel ratio (also called by the
  // ResizeObserver).
  resize() {
    const { width, height } = this.canvas.getBoundingClientRect();
    const ratio = window.devicePixelRatio || 1;
    this.size = { width, height, ratio };
    this.canvas.width = this.background.width = Math.max(1, Math.round(width * ratio));
    this.canvas.height = this.background.height = Math.max(1, Math.round(height * ratio));
    this.rebuild();
  }

  // Redraws what changes only with the domain, histogram, colours or size, then the curve.
  rebuild() {
    const { width, height, ratio } = this.size;
    if (!width || !height) {
      this.redraw();
      return;
    }
    const g = this.background.getContext("2d");
    const plot = this.plot();
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    g.fillStyle = "#17181a";
    g.fillRect(plot.left, plot.top, plot.width, plot.height);

    g.strokeStyle = "#2c2e33"; // opacity grid at quarters
    g.lineWidth = 1;
    g.beginPath();
    for (const a of [0.25, 0.5, 0.75]) {
      const y = Math.round(plot.top + (1 - a) * plot.height) + 0.5;
      g.moveTo(plot.left, y);
      g.lineTo(plot.left + plot.width, y);
    }
    g.stroke();

    if (this.histogram) {
      const n = this.histogram.length, bottom = plot.top + plot.height;
      g.fillStyle = "rgba(200, 205, 215, 0.16)";
      g.beginPath();
      g.moveTo(plot.left, bottom);
      this.histogram.forEach((h, i) => {
        const y = bottom - h * plot.height;
        g.lineTo(plot.left + (i / n) * plot.width, y);
        g.lineTo(plot.left + ((i + 1) / n) * plot.width, y);
      });
      g.lineTo(plot.left + plot.width, bottom);
      g.fill();
    }

    // The colour map as a gradient with a stop at every colour point inside the domain, and
    // the colours at the domain's ends: exact, as the canvas interpolates linearly too.
    const stripTop = plot.top + plot.height + STRIP_GAP;
    const strip = g.createLinearGradient(plot.left, 0, plot.left + plot.width, 0);
    this.fill = this.ctx.createLinearGradient(plot.left, 0, plot.left + plot.width, 0);
    const { lo, hi, unit } = this.domain;
    const stop = (t, rgb) => {
      const css = `rgb(${rgb.map((c) => Math.round(c * 255)).join(",")})`;
      strip.addColorStop(t, css);
      this.fill.addColorStop(t, css);
    };
    stop(0, sampleColor(this.colors, lo));
    for (const [x, ...rgb] of this.colors) if (x > lo && x < hi) stop((x - lo) / (hi - lo), rgb);
    stop(1, sampleColor(this.colors, hi));
    g.fillStyle = strip;
    g.fillRect(plot.left, stripTop, plot.width, STRIP_HEIGHT);

    g.fillStyle = "#9a9ea6";
    g.font = FONT;
    g.textBaseline = "alphabetic";
    const labelY = height - 4, suffix = unit ? ` ${unit}` : "";
    g.textAlign = "left";
    g.fillText(roundValue(lo) + suffix, plot.left, labelY); // the ends as they are, not rounded off
    g.textAlign = "right";
    g.fillText(roundValue(hi) + suffix, plot.left + plot.width, labelY);
    this.redraw();
  }

  redraw() {
    const { width, height, ratio } = this.size;
    this.canvas.dataset.selected = this.selected >= 0 ? String(this.selected) : "";
    if (!width || !height) {
      this.canvas.dataset.points = "[]"; // hidden or not laid out yet: nothing to point at
      return;
    }
    const g = this.ctx, plot = this.plot();
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.clearRect(0, 0, this.canvas.width, this.canvas.height);
    g.drawImage(this.background, 0, 0);
    g.setTransform(ratio, 0, 0, ratio, 0, 0);

    const centres = this.points.map(([x, a]) => this.toPixel(x, a, plot));
    const bottom = plot.top + plot.height, right = plot.left + plot.width;
    if (this.window) {
      g.save();
      g.setLineDash([3, 3]);
      g.strokeStyle = "rgba(78, 161, 255, 0.6)";
      g.lineWidth = 1;
      g.beginPath();
      for (const x of [this.window.lo, this.window.hi]) {
        const px = Math.round(this.toPixel(x, 0, plot)[0]) + 0.5;
        if (px >= plot.left && px <= right) {
          g.moveTo(px, plot.top);
          g.lineTo(px, bottom);
        }
      }
      g.stroke();
      g.restore();
    }
    const first = centres[0], last = centres[centres.length - 1];
    // The curve, extended flat to the plot's edges (curves are clamped at their ends).
    g.save();
    g.beginPath();
    g.rect(plot.left, plot.top - HANDLE_RADIUS, plot.width, plot.height + HANDLE_RADIUS);
    g.clip();
    g.beginPath();
    g.moveTo(plot.left, first[1]);
    for (const [cx, cy] of centres) g.lineTo(cx, cy);
    g.lineTo(right, last[1]);
    g.lineTo(right, bottom);
    g.lineTo(plot.left, bottom);
    g.closePath();
    g.globalAlpha = 0.35;
    g.fillStyle = this.fill;
    g.fill();
    g.globalAlpha = 1;
    g.beginPath();
    g.moveTo(plot.left, first[1]);
    for (const [cx, cy] of centres) g.lineTo(cx, cy);
    g.lineTo(right, last[1]);
    g.strokeStyle = "#e8e8e8";
    g.lineWidth = 1.5;
    g.stroke();
    g.restore();

    centres.forEach(([cx, cy], i) => {
      g.beginPath();
      g.arc(cx, cy, i === this.selected ? HANDLE_RADIUS + 1.5 : HANDLE_RADIUS, 0, 2 * Math.PI);
      g.fillStyle = i === this.selected ? "#4ea1ff" : "#1e1f22";
      g.fill();
      g.strokeStyle = i === this.selected ? "#ffffff" : "#e8e8e8";
      g.lineWidth = 1.5;
      g.stroke();
    });

    if (this.selected >= 0) {
      const [x, a] = this.points[this.selected];
      const { lo, hi, unit } = this.domain;
      g.font = FONT;
      g.textAlign = "right";
      g.textBaseline = "top";
      g.fillStyle = "#ddd";
      g.fillText(`${formatValue(x, hi - lo)}${unit ? ` ${unit}` : ""} · ${a.toFixed(2)}`, right - 2, plot.top + 2);
    }

    this.canvas.dataset.points = JSON.stringify(
      centres.map(([cx, cy]) => [Math.round(cx * 10) / 10, Math.round(cy * 10) / 10]),
    );
  }
}

// A value for the readout: integers for wide ranges (HU), more digits for narrow ones.
function formatValue(v, span) {
  const digits = span >= 100 ? 0 : Math.min(6, Math.max(0, 2 - Math.floor(Math.log10(span || 1))));
  return String(Number(v.toFixed(digits)));
}
