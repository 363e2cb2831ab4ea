// Mouse and touch on the stream canvas, as ParaView and Slicer users expect: left drag orbits,
// right, middle or shift drag pans, the wheel zooms; one finger orbits, two fingers pinch to zoom
// and move to pan. Reports each new camera and when an interaction starts and ends, so the server
// can send interactive frames while the user moves and refine when they stop.

import { dolly, length, orbit, pan, sub } from "./camera.js";

const WHEEL_END_MS = 250; // a wheel "interaction" ends this long after the last wheel event

export class CameraControls {
  // getCamera() → the current camera; onCamera(camera); onInteraction("start" | "end").
  // mirrored() → true while the picture is drawn flipped left-right (FrameView.setMirrored): the
  // horizontal motion flips too, so the volume still follows the pointer.
  constructor(canvas, { getCamera, onCamera, onInteraction, minDistance, mirrored = () => false }) {
    this.canvas = canvas;
    this.getCamera = getCamera;
    this.onCamera = onCamera;
    this.onInteraction = onInteraction;
    this.minDistance = minDistance;
    this.mirrored = mirrored;
    this.pointers = new Map(); // pointerId → {x, y}
    this.mode = null;          // "orbit" | "pan" | "touch"
    this.active = false;
    this.wheelTimer = 0;
    this.pinch = null;

    canvas.addEventListener("pointerdown", (e) => this.down(e));
    canvas.addEventListener("pointermove", (e) => this.move(e));
    canvas.addEventListener("pointerup", (e) => this.up(e));
    canvas.addEventListener("pointercancel", (e) => this.up(e));
    canvas.addEventListener("wheel", (e) => this.wheel(e), { passive: false });
    canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  }

  // The canvas height in CSS pixels: pointer deltas are CSS pixels too.
  height() {
    return this.canvas.getBoundingClientRect().height;
  }

  begin() {
    if (this.active) return;
    this.active = true;
    this.canvas.classList.add("dragging");
    this.onInteraction("start");
  }

  end() {
    if (!this.active) return;
    this.active = false;
    this.canvas.classList.remove("dragging");
    this.onInteraction("end");
  }

  down(e) {
    this.canvas.setPointerCapture(e.pointerId);
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (e.pointerType === "touch") {
      this.mode = "touch";
      this.pinch = this.pointers.size === 2 ? this.pinchState() : null;
    } else {
      this.mode = e.button === 2 || e.button === 1 || e.shiftKey ? "pan" : "orbit";
    }
    e.preventDefault();
    this.begin();
  }

  move(e) {
    const last = this.pointers.get(e.pointerId);
    if (!last) return;
    const dx = (e.clientX - last.x) * (this.mirrored() ? -1 : 1), dy = e.clientY - last.y;
    last.x = e.clientX;
    last.y = e.clientY;
    if (dx === 0 && dy === 0) return;
    const camera = this.getCamera();
    const h = this.height();
    if (this.mode === "orbit") return this.onCamera(orbit(camera, dx, dy, h));
    if (this.mode === "pan") return this.onCamera(pan(camera, dx, dy, h));
    // Touch: one finger orbits; two fingers pinch (zoom) and move together (pan).
    if (this.pointers.size === 1) return this.onCamera(orbit(camera, dx, dy, h));
    if (this.pointers.size === 2 && this.pinch) {
      const now = this.pinchState();
      const sx = this.mirrored() ? -1 : 1;
      let next = pan(camera, sx * (now.cx - this.pinch.cx), now.cy - this.pinch.cy, h);
      if (this.pinch.spread > 0 && now.spread > 0)
        next = dolly(next, now.spread / this.pinch.spread, this.minDistance());
      this.pinch = now;
      this.onCamera(next);
    }
  }

  up(e) {
    if (!this.pointers.delete(e.pointerId)) return;
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
    this.pinch = this.pointers.size === 2 ? this.pinchState() : null;
    if (this.pointers.size === 0) {
      this.mode = null;
      this.end();
    }
  }

  pinchState() {
    const [a, b] = [...this.pointers.values()];
    return {
      cx: (a.x + b.x) / 2, cy: (a.y + b.y) / 2,
      spread: length(sub([a.x, a.y, 0], [b.x, b.y, 0])),
    };
  }

  wheel(e) {
    e.preventDefault();
    // Lines and pages are turned into pixels so a mouse wheel and a touchpad zoom alike.
    const pixels = e.deltaY * (e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? this.height() : 1);
    const factor = Math.exp(-pixels * 0.002);
    if (this.pointers.size === 0) this.begin();
    this.onCamera(dolly(this.getCamera(), factor, this.minDistance()));
    clearTimeout(this.wheelTimer);
    this.wheelTimer = setTimeout(() => {
      if (this.pointers.size === 0) this.end();
    }, WHEEL_END_MS);
  }
}
