// The transfer-function panel: presets, colour map, window/level, the opacity-curve editor and
// ParaView colour-map import for scalar volumes; the label table for label volumes. It turns
// the user's edits into the view JSON's `transferFunction` and `labels` (docs/PROTOCOL.md).
//
//   const panel = new TransferFunctionPanel(root, {onChange(viewFields) {}, onInteraction(state) {}});
//   panel.setDataset(description);   // GET /api/v1/datasets/{name}; resets to the default preset
//   panel.viewFields();              // {transferFunction, labels}, what onChange sends
//   panel.getState(); panel.setState(state); // compact JSON for the URL; setState is quiet
//
// Scalar model, all x in real units: the colours are a normalized colour map `base` ([t, r, g,
// b], t in 0..1) spread over [lo, hi]; the opacities are points inside the data's value range
// (a curve is clamped at its ends, so clipping it to the range changes nothing that is drawn
// and keeps every point on the canvas); the window is [L - W/2, L + W/2]. Window/level maps
// the opacities and the colours linearly from the window they had when it began to be changed
// (as Slicer's shift/scale does), so typing a window and then the old one back restores the curve.

import { COLORMAPS, MAX_ABS_VALUE, MAX_POINTS, colormapByName, parseParaViewColorMap } from "./colormaps.js";
import { LabelTable } from "./label_table.js";
import { OpacityEditor, roundOpacity, roundValue } from "./opacity_editor.js";

const DEFAULT_LABEL_OPACITY = 0.6; // common/render/presets/labels.json, for a description without it
const MAX_IMPORT_BYTES = 4 << 20;

export class TransferFunctionPanel {
  constructor(root, { onChange = () => {}, onInteraction = () => {} } = {}) {
    this.onChange = onChange;
    this.dataset = null; // {kind, range: {min, max}, domain: {lo, hi, unit}, presetNames, curves}
    this.preset = "";
    this.colors = null; // {name: colour-map name or null when custom, label, base, lo, hi}
    this.opacities = null; // [[x, a], ...] sorted, inside the domain
    this.window = null; // {lo, hi}, hi > lo
    this.wlBase = null; // what window/level maps from: {window, opacities, colorLo, colorHi}

    const panel = document.createElement("div");
    panel.className = "tf-panel";
    panel.innerHTML = `
      <div class="tf-row">
        <label for="tf-preset">Preset</label>
        <select id="tf-preset"></select>
        <button id="tf-reset" type="button" title="Back to the dataset's default preset">Reset</button>
      </div>
      <div class="tf-scalar" hidden>
        <div class="tf-row">
          <label for="colormap">Colours</label>
          <select id="colormap">
            <option value="custom" hidden disabled></option>
            ${COLORMAPS.map((m) => `<option value="${escapeHtml(m.name)}">${escapeHtml(m.name)}</option>`).join("")}
          </select>
        </div>
        <canvas id="tf-editor" tabindex="0"
                aria-label="Opacity curve: drag a point to move it, click to add one, double-click or right-click a point to delete it"></canvas>
        <div class="tf-row tf-wl">
          <label for="window">Window<span class="tf-unit"></span></label>
          <input id="window" type="number" step="any" min="0">
          <label for="level">Level<span class="tf-unit"></span></label>
          <input id="level" type="number" step="any">
        </div>
        <div class="tf-row">
          <label class="tf-import" title="A ParaView colour-map file (.json): its colours, and its opacities if it has them, spread across the window">
            Import ParaView colour map…
            <input id="paraview-import" type="file" accept=".json,application/json">
          </label>
        </div>
      </div>
      <div id="label-panel" hidden></div>
      <div id="tf-message" class="tf-message" role="status" aria-live="polite"></div>`;
    root.replaceChildren(panel);
    const $ = (selector) => panel.querySelector(selector);
    this.presetSelect = $("#tf-preset");
    this.scalarPart = $(".tf-scalar");
    this.colormapSelect = $("#colormap");
    this.customOption = $('#colormap option[value="custom"]');
    this.windowInput = $("#window");
    this.levelInput = $("#level");
    this.units = panel.querySelectorAll(".tf-unit");
    this.labelPanel = $("#label-panel");
    this.message = $("#tf-message");

    this.editor = new OpacityEditor($("#tf-editor"), {
      onChange: (points) => {
        this.opacities = points.map(([x, a]) => [x, a]);
        this.wlBase = null;
        this.notice("");
        this.emit();
      },
      onInteraction,
      onNotice: (text) => this.notice(text),
    });
    this.table = new LabelTable(this.labelPanel, { onChange: () => this.emit() });

    this.presetSelect.addEventListener("change", () => this.userAction(() => this.applyPreset(this.presetSelect.value)));
    $("#tf-reset").addEventListener("click", () => this.userAction(() => this.applyPreset(this.dataset.presetNames[0] || "")));
    this.colormapSelect.addEventListener("change", () => this.userAction(() => this.applyColormap(this.colormapSelect.value)));
    this.windowInput.addEventListener("input", () => this.windowLevelInput(this.windowInput));
    this.levelInput.addEventListener("input", () => this.windowLevelInput(this.levelInput));
    for (const input of [this.windowInput, this.levelInput])
      input.addEventListener("change", () => this.dataset && this.showWindowLevel()); // tidy what was typed
    const importInput = $("#paraview-import");
    importInput.addEventListener("change", () => {
      const file = importInput.files && importInput.files[0];
      importInput.value = ""; // the same file can be chosen again
      if (file) this.importFile(file);
    });
  }

  // ---- the API ----

  // Takes the dataset's description and resets to its default preset. Does not call onChange.
  setDataset(description) {
    const d = isObject(description) ? description : {};
    const kind = d.kind === "label" ? "label" : "scalar";
    const r = isObject(d.valueRange) ? d.valueRange : {};
    const range = Number.isFinite(r.min) && Number.isFinite(r.max) && r.max >= r.min ? { min: r.min, max: r.max } : { min: 0, max: 1 };
    const domain = domainOf(range);
    domain.unit = typeof r.unit === "string" ? r.unit : "";
    const presetNames = [...new Set((Array.isArray(d.presets) ? d.presets : []).filter((p) => typeof p === "string" && p))];
    const curves = isObject(d.transferFunctions) ? d.transferFunctions : {};
    this.dataset = { kind, range, domain, presetNames, curves };

    this.presetSelect.replaceChildren(
      ...(presetNames.length ? presetNames : [""]).map((name) => new Option(name || "(none)", name)),
    );
    this.presetSelect.disabled = presetNames.length < 2;
    this.scalarPart.hidden = kind !== "scalar";
    this.labelPanel.hidden = kind !== "label";
    for (const span of this.units) span.textContent = domain.unit ? ` (${domain.unit})` : "";
    this.notice("");
    if (kind === "scalar") {
      this.editor.resize(); // it may just have been shown: no waiting for the ResizeObserver
      this.editor.setDomain(domain.lo, domain.hi, domain.unit);
      this.editor.setHistogram(isObject(d.histogram) ? d.histogram.counts : null);
    } else {
      this.table.setLabels(d.labels, this.labelOpacityOf(presetNames[0]));
    }
    this.applyPreset(presetNames[0] || "");
  }

  // The view's fields for the current transfer function: {transferFunction, labels}, or {}
  // before a dataset.
  viewFields() {
    if (!this.dataset) return {};
    if (this.dataset.kind === "label") return this.table.viewFields();
    return {
      transferFunction: { colors: this.colorPoints(), opacities: this.opacities.map(([x, a]) => [x, a]) },
      labels: [],
    };
  }

  // A compact JSON-able object for the URL (null before a dataset).
  getState() {
    if (!this.dataset) return null;
    if (this.dataset.kind === "label") return { kind: "label", preset: this.preset, ...this.table.getState() };
    const state = {
      kind: "scalar",
      preset: this.preset,
      window: [this.window.lo, this.window.hi],
      opacities: this.opacities.flat(),
    };
    // a colour map from the menu by its name and span, other colours as their points
    if (this.colors.name) state.colormap = [this.colors.name, this.colors.lo, this.colors.hi];
    else state.colors = this.colorPoints().flat();
    return state;
  }

  // Restores getState()'s object. Parts that are malformed or belong to another kind of
  // dataset are ignored; never throws, does not call onChange.
  setState(state) {
    const d = this.dataset;
    if (!d || !isObject(state) || state.kind !== d.kind) return;
    // the preset's own curves first, so what the state lacks is the named preset's, not the default's
    if (d.presetNames.includes(state.preset) && state.preset !== this.preset) this.applyPreset(state.preset);
    if (d.kind === "label") this.table.setState(state);
    else {
      const window = numberPair(state.window);
      if (window && window[1] > window[0]) this.window = { lo: window[0], hi: window[1] };
      const opacities = flatPoints(state.opacities, 2);
      if (opacities && opacities.length >= 2) this.opacities = clipCurve(opacities, d.domain);
      const [name, ...span] = Array.isArray(state.colormap) ? state.colormap : [];
      const map = colormapByName(name), range = numberPair(span);
      const colors = flatPoints(state.colors, 4);
      if (map && range && range[1] >= range[0])
        this.colors = { name: map.name, label: map.name, base: map.points, lo: range[0], hi: range[1] };
      else if (colors && colors.length) this.colors = customColors(colors, "Custom colours");
      this.wlBase = null;
    }
    this.refresh();
  }

  // ---- edits ----

  userAction(action) {
    if (!this.dataset) return;
    this.notice("");
    action();
    this.emit();
  }

  emit() {
    this.onChange(this.viewFields());
  }

  applyPreset(name) {
    const d = this.dataset;
    this.preset = name;
    if (d.kind === "label") {
      this.table.reset(this.labelOpacityOf(name));
      this.refresh();
      return;
    }
    let curves = this.presetCurves(name);
    if (!curves) {
      // no curves from the server (or unreadable ones): the renderer's own default, a ramp
      curves = { colors: [[d.domain.lo, 0, 0, 0], [d.domain.hi, 1, 1, 1]], opacities: [[d.domain.lo, 0], [d.domain.hi, 1]] };
      this.notice(`No curves for preset “${name || "(none)"}”: a grey ramp instead`);
    }
    // the window: the span of the preset's points within the value range
    const xs = [...curves.colors, ...curves.opacities].map((p) => p[0]);
    const lo = Math.max(d.domain.lo, Math.min(...xs)), hi = Math.min(d.domain.hi, Math.max(...xs));
    this.window = hi > lo ? { lo, hi } : { lo: d.domain.lo, hi: d.domain.hi };
    this.colors = customColors(curves.colors, "Preset colours");
    this.opacities = clipCurve(curves.opacities, d.domain);
    this.wlBase = null;
    this.refresh();
  }

  // The preset's curves in real units, sorted, or null when the description has none usable.
  presetCurves(name) {
    const tf = this.dataset.curves[name];
    if (!isObject(tf)) return null;
    let colors = readCurve(tf.colors, 4), opacities = readCurve(tf.opacities, 2);
    if (!colors || !opacities || (!colors.length && !opacities.length)) return null;
    if (tf.relative === true) {
      const { min, max } = this.dataset.range;
      const real = (p) => [roundValue(min + p[0] * (max - min)), ...p.slice(1)];
      colors = colors.map(real);
      opacities = opacities.map(real);
    }
    // as the renderer fills in a missing curve: white, or a ramp 0 -> 1 across the colours
    if (!colors.length) colors = [[opacities[0][0], 1, 1, 1]];
    if (!opacities.length) opacities = [[colors[0][0], 0], [colors[colors.length - 1][0], 1]];
    return { colors, opacities };
  }

  labelOpacityOf(name) {
    const tf = this.dataset.curves[name];
    const a = isObject(tf) ? tf.labelOpacity : undefined;
    return typeof a === "number" && a >= 0 && a <= 1 ? a : DEFAULT_LABEL_OPACITY;
  }

  // A colour map from the menu, spread across the window.
  applyColormap(name) {
    const map = colormapByName(name);
    if (!map || this.dataset.kind !== "scalar") return;
    this.colors = { name: map.name, label: map.name, base: map.points, lo: this.window.lo, hi: this.window.hi };
    this.wlBase = null;
    this.refresh();
  }

  windowLevelInput(input) {
    if (!this.dataset || this.dataset.kind !== "scalar") return;
    const typed = input.value.trim() === "" ? NaN : Number(input.value);
    if (!Number.isFinite(typed) || (input === this.windowInput && typed <= 0)) return; // half-typed: wait
    const { lo, hi } = this.window, span = this.dataset.domain.hi - this.dataset.domain.lo;
    let width = hi - lo, level = (lo + hi) / 2;
    if (input === this.windowInput) width = Math.min(2 * MAX_ABS_VALUE, Math.max(span * 1e-6, typed));
    else level = Math.min(MAX_ABS_VALUE, Math.max(-MAX_ABS_VALUE, typed));
    this.notice("");
    this.setWindow(level - width / 2, level + width / 2);
    this.refresh(input); // not the field being typed in
    this.emit();
  }

  setWindow(lo, hi) {
    if (!(hi > lo)) return; // a width too small for the level's precision
    if (!this.wlBase)
      this.wlBase = { window: this.window, opacities: this.opacities, colorLo: this.colors.lo, colorHi: this.colors.hi };
    const b = this.wlBase, scale = (hi - lo) / (b.window.hi - b.window.lo);
    const map = (x) => clampValue(roundValue(lo + (x - b.window.lo) * scale));
    this.window = { lo, hi };
    this.opacities = clipCurve(b.opacities.map(([x, a]) => [map(x), a]), this.dataset.domain);
    this.colors = { ...this.colors, lo: map(b.colorLo), hi: map(b.colorHi) };
  }

  async importFile(file) {
    if (!this.dataset || this.dataset.kind !== "scalar") return;
    this.notice("");
    let map;
    try {
      if (file.size > MAX_IMPORT_BYTES) throw new Error("the file is larger than 4 MiB");
      map = parseParaViewColorMap(await file.text());
    } catch (e) {
      this.notice(`Import of ${file.name} failed: ${e.message}`, true);
      return;
    }
    if (this.dataset.kind !== "scalar") return; // the dataset changed while the file was read
    // ParaView's way with a preset: spread it over the range in use, here the window
    const xs = [...map.colors, ...(map.opacities || [])].map((p) => p[0]);
    const x0 = Math.min(...xs), x1 = Math.max(...xs);
    const { lo, hi } = this.window;
    const to = (x) => roundValue(x1 > x0 ? lo + ((x - x0) / (x1 - x0)) * (hi - lo) : lo);
    this.colors = customColors(map.colors.map(([x, ...rgb]) => [to(x), ...rgb]), `Imported: ${map.name}`);
    if (map.opacities) this.opacities = clipCurve(map.opacities.map(([x, a]) => [to(x), a]), this.dataset.domain);
    this.wlBase = null;
    this.refresh();
    this.emit();
    this.notice(`Imported “${map.name}”${map.opacities ? " with its opacities" : ""}, spread across the window`);
  }

  // ---- the view ----

  // Shows the model; `typing` is the window/level input being typed in, left as it is.
  refresh(typing = null) {
    this.presetSelect.value = this.preset;
    if (this.dataset.kind !== "scalar") return;
    this.customOption.hidden = this.colors.name !== null;
    this.customOption.textContent = this.colors.label;
    this.colormapSelect.value = this.colors.name || "custom";
    this.showWindowLevel(typing);
    this.editor.setColors(this.colorPoints());
    this.editor.setWindow(this.window.lo, this.window.hi);
    this.editor.setPoints(this.opacities);
  }

  showWindowLevel(typing = null) {
    const { lo, hi } = this.window;
    if (typing !== this.windowInput) this.windowInput.value = String(roundValue(hi - lo));
    if (typing !== this.levelInput) this.levelInput.value = String(roundValue((lo + hi) / 2));
  }

  colorPoints() {
    const { base, lo, hi } = this.colors;
    return base.map(([t, r, g, b]) => [clampValue(roundValue(lo + t * (hi - lo))), r, g, b]);
  }

  notice(text, isError = false) {
    if (this.message.textContent !== text) this.message.textContent = text;
    this.message.classList.toggle("is-error", isError);
  }
}

// ---- curves ----

// The editor's x axis: the value range, widened around a single value; rounded like every x of
// the model (so that points clipped to it survive getState exactly) unless that would empty it.
function domainOf({ min, max }) {
  const [lo, hi] = max > min ? [min, max] : [min - 0.5, min + 0.5];
  return roundValue(hi) > roundValue(lo) ? { lo: roundValue(lo), hi: roundValue(hi) } : { lo, hi };
}

// Custom colours (a preset's, an import's, a state's) as a colour map over their own span.
// t is not rounded: colorPoints() gives back the very x (rounded) these points had.
function customColors(points, label) {
  const x0 = points[0][0], x1 = points[points.length - 1][0];
  const base = points.map(([x, r, g, b]) => [x1 > x0 ? (x - x0) / (x1 - x0) : 0, r, g, b]);
  return { name: null, label, base, lo: x0, hi: x1 };
}

// The opacity curve restricted to [lo, hi]: points outside are replaced by the curve's value
// at the bound, so what is drawn inside does not change. Always at least 2 points.
function clipCurve(points, { lo, hi }) {
  const out = [];
  if (points[0][0] < lo) out.push([lo, opacityAt(points, lo)]);
  for (const [x, a] of points) if (x >= lo && x <= hi) out.push([x, a]);
  if (points[points.length - 1][0] > hi) out.push([hi, opacityAt(points, hi)]);
  return out.length >= 2 ? out : [[lo, opacityAt(points, lo)], [hi, opacityAt(points, hi)]];
}

// The piecewise-linear curve at x, clamped at its ends (as the renderer evaluates it).
function opacityAt(points, x) {
  const n = points.length;
  if (x <= points[0][0]) return points[0][1];
  if (x >= points[n - 1][0]) return points[n - 1][1];
  const i = points.findIndex((p) => p[0] > x);
  const [x0, a0] = points[i - 1], [x1, a1] = points[i];
  return roundOpacity(x1 > x0 ? a0 + ((a1 - a0) * (x - x0)) / (x1 - x0) : a0);
}

// A description's or a state's curve ([[x, c...], ...] with `width` numbers each) checked,
// rounded as the model's numbers are (roundOpacity suits colour components too) and sorted;
// null if malformed.
function readCurve(list, width) {
  if (!Array.isArray(list) || list.length > MAX_POINTS) return null;
  const out = [];
  for (const p of list) {
    if (!Array.isArray(p) || p.length !== width || !p.every(Number.isFinite)) return null;
    out.push([clampValue(roundValue(p[0])), ...p.slice(1).map(roundOpacity)]);
  }
  return out.sort((a, b) => a[0] - b[0]);
}

// A state's flat [x, c..., x, c..., ...] as points of `width` numbers, or null.
function flatPoints(flat, width) {
  if (!Array.isArray(flat) || flat.length % width || flat.length > width * MAX_POINTS) return null;
  const points = [];
  for (let i = 0; i < flat.length; i += width) points.push(flat.slice(i, i + width));
  return readCurve(points, width);
}

function numberPair(v) {
  return Array.isArray(v) && v.length === 2 && v.every((x) => Number.isFinite(x) && Math.abs(x) <= MAX_ABS_VALUE) ? v : null;
}

const clampValue = (x) => Math.min(MAX_ABS_VALUE, Math.max(-MAX_ABS_VALUE, x));
const isObject = (v) => v !== null && typeof v === "object" && !Array.isArray(v);
const escapeHtml = (s) => s.replace(/[&<>"]/g, (c) => `&#${c.charCodeAt(0)};`);
