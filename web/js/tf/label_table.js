// The label table of a label volume: a row per label with its visibility, colour and opacity,
// a live filter, show/hide for the filtered rows and the opacity of all labels. A virtual list
// (fixed row height, only the rows in view plus a margin are in the DOM, a spacer gives the
// scroll height) keeps 10,000 labels as quick as 10.
//
// What the renderer draws (common/render/transfer_function.cpp): a label listed in the view's
// `labels` gets exactly that rgba; any other label its dataset colour with opacity
// (dataset alpha / 255) x labelOpacity; label 0 is transparent unless listed. The table keeps the
// user's edits as overrides of the dataset's labels (a colour, an opacity, hidden) and every row
// shows the colour and opacity that will be drawn. An override of the colour alone keeps the
// label's opacity following labelOpacity; an edited opacity is the label's own from then on.

const ROW_HEIGHT = 24; // CSS px; tf.css gives .label-row the same height
const OVERSCAN = 10; // rows rendered above and below the visible ones

export class LabelTable {
  constructor(root, { onChange }) {
    this.onChange = onChange;
    this.labels = []; // {value, name, rgb: [0..255 x3], alpha: 0..255, key}, by value, no label 0
    this.byValue = new Map(); // value -> label
    this.overrides = new Map(); // value -> {rgb?, opacity?, hidden?}
    this.filtered = []; // the labels the filter matches
    this.labelOpacity = 0.5;
    this.pool = []; // row elements, reused as the list scrolls

    root.innerHTML = `
      <div class="tf-row">
        <input id="label-search" type="search" placeholder="Filter by name or value" aria-label="Filter labels">
        <span id="label-count" class="label-count"></span>
      </div>
      <div class="tf-row">
        <button id="labels-show-all" type="button" title="Show every label the filter lists">Show all</button>
        <button id="labels-hide-all" type="button" title="Hide every label the filter lists">Hide all</button>
        <label class="label-opacity-all">Opacity
          <input id="label-opacity" type="range" min="0" max="1" step="0.01"
                 title="The opacity of every label without an opacity of its own">
          <output></output>
        </label>
      </div>
      <div id="label-list" class="label-list">
        <div class="label-spacer"></div>
        <div class="label-empty" hidden>This dataset names no labels</div>
      </div>`;
    const $ = (selector) => root.querySelector(selector);
    this.search = $("#label-search");
    this.count = $("#label-count");
    this.opacityAll = $("#label-opacity");
    this.opacityOutput = $(".label-opacity-all output");
    this.list = $("#label-list");
    this.spacer = $(".label-spacer");
    this.empty = $(".label-empty");

    this.search.addEventListener("input", () => this.applyFilter());
    $("#labels-show-all").addEventListener("click", () => this.setFilteredHidden(false));
    $("#labels-hide-all").addEventListener("click", () => this.setFilteredHidden(true));
    this.opacityAll.addEventListener("input", () => {
      this.labelOpacity = clampUnit(Number(this.opacityAll.value));
      this.showOpacityAll();
      this.renderRows();
      this.onChange();
    });
    this.list.addEventListener("input", (e) => this.rowInput(e));
    this.list.addEventListener("scroll", () => this.renderRows());
    new ResizeObserver(() => this.renderRows()).observe(this.list);
  }

  // labels: the description's [{value, name, rgba: [0..255 x4]}]; labelOpacity: the preset's.
  // Clears the edits and the filter.
  setLabels(labels, labelOpacity) {
    this.labels = [];
    this.byValue.clear();
    for (const l of Array.isArray(labels) ? labels : []) {
      const value = l && l.value;
      if (!Number.isInteger(value) || value <= 0 || value > 65535 || this.byValue.has(value)) continue;
      const rgba = Array.isArray(l.rgba) ? l.rgba.map(toByte) : [255, 255, 255, 255];
      while (rgba.length < 4) rgba.push(255);
      const name = typeof l.name === "string" && l.name ? l.name : `Label ${value}`;
      const label = { value, name, rgb: rgba.slice(0, 3), alpha: rgba[3], key: name.toLowerCase() };
      this.labels.push(label);
      this.byValue.set(value, label);
    }
    this.labels.sort((a, b) => a.value - b.value);
    this.search.value = "";
    this.reset(labelOpacity);
  }

  // Back to the dataset's own colours, with the given opacity of all labels.
  reset(labelOpacity) {
    this.overrides.clear();
    this.labelOpacity = clampUnit(labelOpacity);
    this.opacityAll.value = String(this.labelOpacity);
    this.showOpacityAll();
    this.applyFilter();
  }

  // The view's fields: labelOpacity and the labels that differ from the dataset's own.
  viewFields() {
    const labels = [];
    for (const label of this.labels) {
      if (!this.overrides.has(label.value)) continue;
      const [r, g, b] = this.colorOf(label).map((c) => round4(c / 255));
      labels.push({ value: label.value, rgba: [r, g, b, this.isHidden(label) ? 0 : round4(this.opacityOf(label))] });
    }
    return { transferFunction: { labelOpacity: this.labelOpacity }, labels };
  }

  // Compact, for a URL: the opacity of all labels and the overrides as strings. `hidden` lists
  // runs of consecutive (in the table) hidden labels as "first-last" or "value", comma-separated;
  // `colors` "value:rrggbb,..."; `opacities` "value:opacity,...". Empty parts are left out.
  getState() {
    const state = { labelOpacity: this.labelOpacity };
    const hidden = [], colors = [], opacities = [];
    let run = null;
    for (const label of this.labels) {
      const o = this.overrides.get(label.value);
      if (o && o.hidden) {
        if (run) run[1] = label.value;
        else hidden.push((run = [label.value, label.value]));
      } else run = null;
      if (o && o.rgb) colors.push(`${label.value}:${hex(o.rgb)}`);
      if (o && o.opacity !== undefined) opacities.push(`${label.value}:${o.opacity}`);
    }
    if (hidden.length) state.hidden = hidden.map(([a, b]) => (a === b ? `${a}` : `${a}-${b}`)).join(",");
    if (colors.length) state.colors = colors.join(",");
    if (opacities.length) state.opacities = opacities.join(",");
    return state;
  }

  // Restores getState()'s object; what is malformed or names no label of this dataset is skipped.
  setState(state) {
    this.overrides.clear();
    if (typeof state.labelOpacity === "number" && Number.isFinite(state.labelOpacity))
      this.labelOpacity = clampUnit(state.labelOpacity);
    for (const [first, last] of parseList(state.hidden, /^(\d+)(?:-(\d+))?$/, (m) => [+m[1], +(m[2] || m[1])]))
      for (const label of this.labelsBetween(first, last)) this.patch(label, { hidden: true });
    for (const [value, rgb] of parseList(state.colors, /^(\d+):([0-9a-f]{6})$/i, (m) => [+m[1], parseHex(m[2])]))
      if (this.byValue.has(value)) this.patch(this.byValue.get(value), { rgb });
    for (const [value, opacity] of parseList(state.opacities, /^(\d+):([0-9.]+)$/, (m) => [+m[1], +m[2]]))
      if (this.byValue.has(value) && opacity >= 0 && opacity <= 1)
        this.patch(this.byValue.get(value), { opacity: round4(opacity) });
    this.opacityAll.value = String(this.labelOpacity);
    this.showOpacityAll();
    this.applyFilter();
  }

  // ---- the model ----

  colorOf(label) {
    const o = this.overrides.get(label.value);
    return (o && o.rgb) || label.rgb;
  }

  opacityOf(label) {
    const o = this.overrides.get(label.value);
    return o && o.opacity !== undefined ? o.opacity : (label.alpha / 255) * this.labelOpacity;
  }

  isHidden(label) {
    const o = this.overrides.get(label.value);
    return Boolean(o && o.hidden);
  }

  // Merges a change into the label's override, dropping what equals the dataset's own.
  patch(label, change) {
    const o = { ...this.overrides.get(label.value), ...change };
    if (o.rgb && o.rgb.every((c, k) => c === label.rgb[k])) delete o.rgb;
    if (!o.hidden) delete o.hidden;
    if (o.opacity === undefined) delete o.opacity;
    if (Object.keys(o).length) this.overrides.set(label.value, o);
    else this.overrides.delete(label.value);
  }

  // The labels with first <= value <= last, by bisection (a range may span all 65535 values).
  labelsBetween(first, last) {
    let lo = 0, hi = this.labels.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.labels[mid].value < first) lo = mid + 1;
      else hi = mid;
    }
    const out = [];
    for (let i = lo; i < this.labels.length && this.labels[i].value <= last; i++) out.push(this.labels[i]);
    return out;
  }

  // ---- the view ----

  applyFilter() {
    const q = this.search.value.trim().toLowerCase();
    this.filtered = q ? this.labels.filter((l) => l.key.includes(q) || String(l.value).includes(q)) : this.labels;
    this.count.textContent = `${this.filtered.length} of ${this.labels.length} labels`;
    this.empty.hidden = this.labels.length > 0;
    this.spacer.style.height = `${this.filtered.length * ROW_HEIGHT}px`;
    this.renderRows();
  }

  setFilteredHidden(hidden) {
    for (const label of this.filtered) this.patch(label, { hidden });
    this.renderRows();
    this.onChange();
  }

  showOpacityAll() {
    this.opacityOutput.textContent = this.labelOpacity.toFixed(2);
  }

  // Lays the rows in view (plus OVERSCAN) onto pooled row elements.
  renderRows() {
    const height = this.list.clientHeight || 20 * ROW_HEIGHT; // before layout: a screenful
    const first = Math.max(0, Math.floor(this.list.scrollTop / ROW_HEIGHT) - OVERSCAN);
    const end = Math.min(this.filtered.length, Math.ceil((this.list.scrollTop + height) / ROW_HEIGHT) + OVERSCAN);
    const count = Math.max(0, end - first);
    while (this.pool.length < count) this.pool.push(this.spacer.appendChild(createRow()));
    this.pool.forEach((row, k) => {
      row.hidden = k >= count;
      if (k < count) this.fillRow(row, this.filtered[first + k], first + k);
    });
  }

  fillRow(row, label, index) {
    const [visible, swatch, name, opacity] = row.children;
    const hidden = this.isHidden(label);
    row.dataset.value = String(label.value);
    row.listIndex = index; // its place in the filtered list, to fill it again after an edit
    row.style.transform = `translateY(${index * ROW_HEIGHT}px)`;
    row.classList.toggle("is-hidden", hidden);
    row.classList.toggle("is-edited", this.overrides.has(label.value));
    visible.checked = !hidden;
    // a screen reader says which of the rows' like controls it is on
    visible.setAttribute("aria-label", `Show ${label.name}`);
    swatch.setAttribute("aria-label", `Colour of ${label.name}`);
    opacity.setAttribute("aria-label", `Opacity of ${label.name}`);
    swatch.value = `#${hex(this.colorOf(label))}`;
    name.firstChild.textContent = label.name;
    name.lastChild.textContent = String(label.value);
    name.title = `${label.name} (${label.value})`;
    opacity.value = String(this.opacityOf(label));
  }

  // One listener for every row's inputs.
  rowInput(e) {
    const row = e.target.closest(".label-row");
    const label = row && this.byValue.get(Number(row.dataset.value));
    if (!label) return;
    if (e.target.classList.contains("label-visible")) this.patch(label, { hidden: !e.target.checked });
    else if (e.target.classList.contains("label-swatch")) this.patch(label, { rgb: parseHex(e.target.value.slice(1)) });
    else if (e.target.classList.contains("label-opacity"))
      // moving the opacity of a hidden label shows it: that is what the user is looking for
      this.patch(label, { opacity: round4(clampUnit(Number(e.target.value))), hidden: false });
    else return;
    this.fillRow(row, label, row.listIndex);
    this.onChange();
  }
}

function createRow() {
  const row = document.createElement("div");
  row.className = "label-row";
  row.innerHTML = `
    <input class="label-visible" type="checkbox" aria-label="Visible">
    <input class="label-swatch" type="color" aria-label="Colour">
    <span class="label-name"><span></span><span class="label-value"></span></span>
    <input class="label-opacity" type="range" min="0" max="1" step="0.05" aria-label="Opacity">`;
  // innerHTML's whitespace would sit between the cells: keep the elements only
  for (const node of [...row.childNodes]) if (node.nodeType !== Node.ELEMENT_NODE) node.remove();
  return row;
}

// Splits "a,b,c" and keeps the parts that match `re`, converted by `read`.
function parseList(text, re, read) {
  if (typeof text !== "string") return [];
  const out = [];
  for (const part of text.split(",")) {
    const m = re.exec(part.trim());
    if (m) out.push(read(m));
  }
  return out;
}

const toByte = (v) => (typeof v === "number" && Number.isFinite(v) ? Math.round(Math.min(255, Math.max(0, v))) : 255);
// 0..1 to 4 decimals (the server's float32 0.6 arrives as 0.6000000238418579); 0.5, the
// renderer's default labelOpacity, for what is not a number
const clampUnit = (v) => (typeof v === "number" && Number.isFinite(v) ? round4(Math.min(1, Math.max(0, v))) : 0.5);
const round4 = (v) => Math.round(v * 1e4) / 1e4;
const hex = (rgb) => rgb.map((c) => c.toString(16).padStart(2, "0")).join("");
const parseHex = (h) => [0, 2, 4].map((k) => parseInt(h.slice(k, k + 2), 16));
