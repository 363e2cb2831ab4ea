// The clip box: an axis-aligned box in the volume frame (mm, [0, extent]) outside which nothing
// is drawn, as 3D Slicer's crop ROI and ParaView's box clip. The view field is `clip`
// (docs/PROTOCOL.md): {min, max} in mm, or null for none. Each axis has a pair of sliders (the
// box's two faces) named after the patient direction the volume axis runs towards.
//   const box = new ClipBox(root, {onChange(viewFields) {}, onInteraction(state) {}});
//   box.setDataset(description); box.viewFields() -> {clip: ...}

const STEPS = 1000;      // slider positions across an axis
const MIN_GAP = 5;       // faces stay this many positions apart: min < max on every axis

// Patient directions in LPS and their names, for the axis labels.
const TOWARDS = [["R", "L"], ["A", "P"], ["I", "S"]];

// "R → L" for a volume axis whose LPS direction is `d` (its largest component's axis and sign).
function axisName(d, fallback) {
  if (!Array.isArray(d) || d.length !== 3 || !d.every(Number.isFinite)) return fallback;
  let a = 0;
  for (let i = 1; i < 3; ++i) if (Math.abs(d[i]) > Math.abs(d[a])) a = i;
  if (!(Math.abs(d[a]) > 0)) return fallback;
  const [neg, pos] = TOWARDS[a];
  return d[a] > 0 ? `${neg} → ${pos}` : `${pos} → ${neg}`;
}

export class ClipBox {
  constructor(root, { onChange = () => {}, onInteraction = () => {} } = {}) {
    this.callbacks = { onChange, onInteraction };
    this.extent = [1, 1, 1];
    this.held = false; // a face held with the pointer: the interaction is on
    this.enabled = root.querySelector("#clip-enabled");
    this.reset = root.querySelector("#clip-reset");
    this.axes = [0, 1, 2].map((a) => ({
      name: root.querySelector(`#clip-name-${a}`),
      lo: root.querySelector(`#clip-min-${a}`),
      hi: root.querySelector(`#clip-max-${a}`),
      out: root.querySelector(`#clip-out-${a}`),
    }));
    for (const axis of this.axes)
      for (const input of [axis.lo, axis.hi]) {
        input.min = "0";
        input.max = String(STEPS);
        input.step = "1";
        input.addEventListener("pointerdown", (e) => {
          if (e.button !== 0) return; // a right click moves nothing and may never see its pointerup
          this.held = true;
          this.callbacks.onInteraction("start");
        });
        input.addEventListener("input", () => {
          this.keepApart(axis, input);
          if (!this.enabled.checked) this.enabled.checked = true; // moving a face turns it on
          this.changed();
        });
        // The end on release, moved or not (a click that moved nothing holds no interaction),
        // and on change (keys move a face without a pointer).
        for (const type of ["pointerup", "pointercancel", "lostpointercapture"])
          input.addEventListener(type, () => this.release());
        input.addEventListener("change", () => {
          this.held = false;
          this.callbacks.onInteraction("end");
        });
      }
    window.addEventListener("blur", () => this.release()); // a release outside the page
    this.enabled.addEventListener("change", () => {
      this.changed();
      this.callbacks.onInteraction("end");
    });
    this.reset.addEventListener("click", () => {
      this.setPositions(null);
      this.changed();
      this.callbacks.onInteraction("end");
    });
    this.setPositions(null);
  }

  release() {
    if (!this.held) return;
    this.held = false;
    this.callbacks.onInteraction("end");
  }

  // A box as the view and a link give it: {min, max}, three finite numbers each, min < max.
  static isBox(state) {
    const valid = (v) => Array.isArray(v) && v.length === 3 && v.every(Number.isFinite);
    return !!state && valid(state.min) && valid(state.max) && state.min.every((v, a) => v < state.max[a]);
  }

  // A new dataset: the sliders span its extent, the box is off and whole.
  setDataset(description) {
    const e = description?.extent;
    this.extent = Array.isArray(e) && e.length === 3 && e.every((v) => Number.isFinite(v) && v > 0) ? e : [1, 1, 1];
    this.axes.forEach((axis, a) => {
      axis.name.textContent = axisName(description?.directions?.[a], ["x", "y", "z"][a]);
    });
    this.setPositions(null);
  }

  // The box in the view's form: {clip: {min, max}} in mm, or {clip: null} when off.
  viewFields() {
    return { clip: this.box() };
  }

  box() {
    if (!this.enabled.checked) return null;
    // Six significant digits: short in a link, and faces MIN_GAP positions apart stay apart.
    const mm = (input, a) => Number((Number(input.value) / STEPS * this.extent[a]).toPrecision(6));
    return {
      min: this.axes.map((axis, a) => mm(axis.lo, a)),
      max: this.axes.map((axis, a) => mm(axis.hi, a)),
    };
  }

  // The state a link keeps: the box in mm, or null.
  getState() {
    return this.box();
  }

  // A box from a link (mm; clamped to the extent, faces kept apart), or null for none. False,
  // and the box unchanged, when `state` is neither (the viewer's start names it in its warning).
  setState(state) {
    if (state === null) {
      this.setPositions(null);
      return true;
    }
    if (!ClipBox.isBox(state)) return false;
    this.setPositions(state);
    return true;
  }

  setPositions(box) {
    this.enabled.checked = box !== null;
    this.axes.forEach((axis, a) => {
      const at = (mm) => Math.round(Math.min(1, Math.max(0, mm / this.extent[a])) * STEPS);
      let lo = box ? at(box.min[a]) : 0, hi = box ? at(box.max[a]) : STEPS;
      if (hi - lo < MIN_GAP) { // a box thinner than the sliders resolve: as thin as they allow
        lo = Math.min(lo, STEPS - MIN_GAP);
        hi = lo + MIN_GAP;
      }
      axis.lo.value = String(lo);
      axis.hi.value = String(hi);
    });
    this.showValues();
  }

  // The face being moved stops MIN_GAP short of the other one.
  keepApart(axis, moved) {
    const lo = Number(axis.lo.value), hi = Number(axis.hi.value);
    if (hi - lo >= MIN_GAP) return;
    if (moved === axis.lo) axis.lo.value = String(Math.max(0, hi - MIN_GAP));
    else axis.hi.value = String(Math.min(STEPS, lo + MIN_GAP));
    if (Number(axis.hi.value) - Number(axis.lo.value) < MIN_GAP) { // pushed against an end
      if (moved === axis.lo) axis.hi.value = String(Number(axis.lo.value) + MIN_GAP);
      else axis.lo.value = String(Number(axis.hi.value) - MIN_GAP);
    }
  }

  showValues() {
    this.axes.forEach((axis, a) => {
      const digits = this.extent[a] < 10 ? 2 : this.extent[a] < 100 ? 1 : 0;
      const mm = (input) => (Number(input.value) / STEPS * this.extent[a]).toFixed(digits);
      axis.out.value = `${mm(axis.lo)}–${mm(axis.hi)}`;
    });
  }

  changed() {
    this.showValues();
    this.callbacks.onChange(this.viewFields());
  }
}
