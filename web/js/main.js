// The viewer: wires the page's parts together. The client owns the view (dataset, camera,
// transfer function, clip box, method, pre-integration, settings); every edit goes to the server as a stream input and into
// the URL, and every (re)connection's hello carries the whole of it.

import { Api, ApiError } from "./api.js";
import { anatomicalView, copyCamera, isMirrored, length, validCamera } from "./camera.js";
import { CameraControls } from "./camera_controls.js";
import { ClipBox } from "./clip_box.js";
import { FrameView } from "./frame_view.js";
import { drawOrientationMarker } from "./orientation_marker.js";
import { readUrlState, writeUrlState } from "./state.js";
import { StatusLine } from "./status.js";
import { Stream } from "./stream.js";
import { TransferFunctionPanel } from "./tf/transfer_function_panel.js";

const $ = (id) => document.getElementById(id);

// The stream settings the panel edits, with their controls (docs/PROTOCOL.md, "Settings").
const SETTINGS = {
  tauInteractive: { id: "tau-interactive", parse: Number },
  tauStill: { id: "tau-still", parse: Number },
  adaptive: { id: "adaptive", checkbox: true },
  frameBudgetMs: { id: "frame-budget", parse: (v) => Math.min(10000, Math.max(1, Math.round(Number(v)))) },
  qualityInteractive: { id: "quality-interactive", parse: (v) => Math.round(Number(v)) },
  qualityStill: { id: "quality-still", parse: (v) => Math.round(Number(v)) },
  resolutionScale: { id: "resolution-scale", parse: Number },
};
const METHODS = ["split", "nearest", "linear"];
const BLENDS = ["composite", "maximum"];
const UNLIT = { ambient: 1, diffuse: 0, specular: 0, shininess: 1 };

// A PNG flipped left-right, still lossless (the picture of a left-handed scanner frame as shown).
async function mirroredPng(blob) {
  const bitmap = await createImageBitmap(blob);
  const canvas = document.createElement("canvas");
  canvas.width = bitmap.width;
  canvas.height = bitmap.height;
  const g = canvas.getContext("2d");
  g.setTransform(-1, 0, 0, 1, bitmap.width, 0);
  g.drawImage(bitmap, 0, 0);
  bitmap.close();
  return new Promise((resolve, reject) =>
    canvas.toBlob((b) => (b ? resolve(b) : reject(new Error("the PNG could not be flipped"))), "image/png"));
}

// This tab's stream session id (kept across reloads of the tab, new for every tab).
function sessionId() {
  const key = "svr.session";
  let id = sessionStorage.getItem(key);
  if (!id) {
    const bytes = crypto.getRandomValues(new Uint8Array(8));
    id = "v-" + Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
    sessionStorage.setItem(key, id);
  }
  return id;
}

class Viewer {
  constructor() {
    this.api = new Api();
    this.status = new StatusLine($("status"));
    this.datasets = [];
    this.description = null;
    this.dataset = "";
    this.camera = null;
    this.method = "split";
    this.blend = "composite";
    this.preintegration = false; // linear only (docs/PROTOCOL.md); kept while another method shows
    this.lighting = true;
    this.settings = this.readSettingsControls();
    this.pendingView = null; // view fields waiting for the next animation frame
    this.frameScheduled = false;
    this.messageTimer = 0;
    this.datasetTurn = 0;         // counts useDataset calls: the last one wins
    this.streamTurn = 0;          // counts stream states other than "connecting"
    this.refusedDatasets = new Set(); // refused by the server since the last ready

    this.frames = new FrameView($("view"), {
      onDrawn: (header, latency) => this.status.frame(header, latency),
      onResize: ([width, height]) => this.stream?.send({ type: "viewport", width, height }),
    });
    this.panel = new TransferFunctionPanel($("tf-root"), {
      onChange: (fields) => this.queueView(fields),
      onInteraction: (state) => this.interaction(state),
    });
    this.clip = new ClipBox($("clip"), {
      onChange: (fields) => this.queueView(fields),
      onInteraction: (state) => this.interaction(state),
    });
    // The session id keeps this tab's stream on one server behind a proxy (nginx hashes it),
    // and on the same one after a reconnect while that server lives.
    const wsUrl = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/api/v1/stream` +
      `?session=${encodeURIComponent(sessionId())}`;
    this.stream = new Stream(wsUrl, () => this.hello(), {
      onReady: (m) => this.onReady(m),
      onFrame: (header, blob, bytes) => {
        this.status.bytes(bytes);
        this.frames.push(header, blob);
      },
      onText: (m) => this.onText(m),
      onState: (s) => this.onStreamState(s).catch((e) => this.showMessage("error", `The stream failed: ${e.message}`)),
    });
    new CameraControls($("view"), {
      getCamera: () => this.camera,
      onCamera: (camera) => this.setCamera(camera),
      onInteraction: (state) => this.interaction(state),
      minDistance: () => 0.01 * length(this.description?.extent ?? [1, 1, 1]),
      mirrored: () => this.frames.mirrored,
    });
    this.wireControls();
  }

  // ---- start-up ----

  async start() {
    const { state, problems } = readUrlState();
    if (state.camera !== undefined && !validCamera(state.camera)) problems.push("camera");
    if (state.clip !== undefined && state.clip !== null && !ClipBox.isBox(state.clip)) problems.push("clip");
    if (problems.length)
      this.showMessage("warning", `The link's ${problems.join(", ")} could not be read; using defaults for it.`, 8000);
    this.datasets = await this.loadDatasets();
    this.showDatasets();
    if (this.datasets.length === 0) {
      this.status.setConnection("error", "no data");
      return this.showMessage("error", "The server has no datasets. Build one with `svr-preprocess build VOLUME -o DIR/NAME` and restart svr-server --data DIR.");
    }
    let name = state.dataset;
    if (name && !this.datasets.some((d) => d.name === name)) {
      this.showMessage("warning", `The link's dataset "${name}" is not on this server; showing ${this.datasets[0].name}.`, 8000);
      name = undefined;
    }
    await this.useDataset(name ?? this.datasets[0].name, name ? state : {});
    this.stream.start();
  }

  showDatasets() {
    $("dataset").replaceChildren(...this.datasets.map((d) => new Option(d.title && d.title !== d.name ? `${d.name} (${d.title})` : d.name, d.name)));
    $("dataset").value = this.dataset;
  }

  // The dataset list, asking for a token while the server refuses and retrying while it is down.
  async loadDatasets() {
    for (let attempt = 0; ; ++attempt) {
      try {
        return await this.api.datasets();
      } catch (e) {
        if (!(e instanceof ApiError)) throw e;
        if (e.status === 401) {
          await this.askToken(this.api.token ? "The server refused that token." : "");
          continue;
        }
        const delay = Math.min(10000, 500 * 2 ** attempt);
        this.status.setConnection("disconnected");
        // a connection message: the ready that follows the list hides it
        this.showMessage("error", `${e.message} Retrying in ${Math.round(delay / 1000)} s.`, 0, true);
        await new Promise((resolve) => setTimeout(resolve, delay));
      }
    }
  }

  askToken(problem) {
    const dialog = $("token-dialog");
    $("token-problem").textContent = problem;
    $("token-input").value = "";
    return new Promise((resolve) => {
      let submitted = false;
      $("token-form").onsubmit = () => {
        submitted = true;
        this.api.setToken($("token-input").value.trim());
        resolve();
      };
      // Esc closes a modal dialog whatever the page does; nothing can go on without the token,
      // so the dialog comes back rather than leave the viewer waiting on one no one sees.
      dialog.onclose = () => {
        if (submitted || dialog.open) return;
        $("token-problem").textContent = "The viewer cannot connect without the server's token.";
        dialog.showModal();
      };
      if (!dialog.open) dialog.showModal();
    });
  }

  // Describes `name` and makes it the current dataset, taking what `state` gives (from a link)
  // over the dataset's defaults. False when a later call came while this one was described
  // (quick choices in the menu): the last one wins, whatever order the answers come in.
  async useDataset(name, state = {}) {
    const turn = ++this.datasetTurn;
    const description = await this.api.describe(name).catch((e) => {
      if (turn === this.datasetTurn) throw e;
    });
    if (turn !== this.datasetTurn) return false;
    this.description = description;
    this.dataset = name;
    this.frames.setMirrored(isMirrored(description.directions));
    $("dataset").value = name;
    this.panel.setDataset(description);
    if (state.tf) this.panel.setState(state.tf);
    this.clip.setDataset(description);
    if (state.clip !== undefined) this.clip.setState(state.clip); // one start() checked
    this.camera = validCamera(state.camera) ?? copyCamera(description.defaultView.camera);
    if (METHODS.includes(state.method)) this.method = state.method;
    $("method").value = this.method;
    if (BLENDS.includes(state.blend)) this.blend = state.blend;
    $("blend").value = this.blend;
    if (typeof state.preintegration === "boolean") this.preintegration = state.preintegration;
    this.showPreintegration();
    if (state.settings && typeof state.settings === "object") this.writeSettingsControls(state.settings);
    if (typeof state.lighting === "boolean") this.lighting = state.lighting;
    $("lighting").checked = this.lighting;
    this.cameraChanged();
    return true;
  }

  // ---- the view ----

  currentView() {
    return {
      camera: this.camera,
      method: this.method,
      blendMode: this.blend,
      preintegration: this.preintegration,
      lighting: this.lighting ? this.description.defaultView.lighting : UNLIT,
      ...this.panel.viewFields(),
      ...this.clip.viewFields(),
    };
  }

  hello() {
    const hello = {
      dataset: this.dataset,
      view: { ...this.currentView(), size: this.frames.viewport() },
      settings: this.settings,
    };
    if (this.api.token) hello.token = this.api.token;
    return hello;
  }

  urlState() {
    return {
      dataset: this.dataset, camera: this.camera, tf: this.panel.getState(), clip: this.clip.getState(),
      method: this.method,
      blend: this.blend, preintegration: this.preintegration, settings: this.settings,
      lighting: this.lighting,
    };
  }

  setCamera(camera) {
    this.camera = camera;
    this.cameraChanged();
    this.queueView({ camera });
  }

  cameraChanged() {
    drawOrientationMarker($("orientation"), this.camera, this.description?.directions,
                          this.frames.mirrored);
    writeUrlState(() => this.urlState());
  }

  // Edits are merged and sent once per animation frame: one input per frame the screen can show.
  queueView(fields) {
    this.pendingView = { ...this.pendingView, ...fields };
    writeUrlState(() => this.urlState());
    if (this.frameScheduled) return;
    this.frameScheduled = true;
    requestAnimationFrame(() => {
      this.frameScheduled = false;
      this.flushView();
    });
  }

  flushView() {
    const view = this.pendingView;
    this.pendingView = null;
    if (view) this.stream.send({ type: "view", view });
  }

  // Interaction start and end go at once; the edit still waiting for its animation frame goes
  // before an end (a pointerup often comes in the frame of the last move), so the server
  // refines the view the user stopped at instead of starting over after stillDelayMs.
  interaction(state) {
    if (state === "end") this.flushView();
    this.stream.sendInteraction(state);
  }

  // A one-off change (a button, a menu): its frame should refine at once, not after stillDelay.
  discreteChange(fields) {
    this.queueView(fields);
    this.interaction("end");
  }

  // ---- controls ----

  wireControls() {
    $("reset-view").onclick = () => {
      this.camera = copyCamera(this.description.defaultView.camera);
      this.cameraChanged();
      this.discreteChange({ camera: this.camera });
    };
    for (const key of ["A", "P", "L", "R", "S", "I"]) {
      $(`view-${key}`).onclick = () => {
        this.camera = anatomicalView(this.camera, key, this.description);
        this.cameraChanged();
        this.discreteChange({ camera: this.camera });
      };
    }
    $("method").onchange = () => {
      this.method = $("method").value;
      this.showPreintegration();
      this.discreteChange({ method: this.method });
    };
    $("preintegration").onchange = () => {
      this.preintegration = $("preintegration").checked;
      this.discreteChange({ preintegration: this.preintegration });
    };
    $("blend").onchange = () => {
      this.blend = $("blend").value;
      this.discreteChange({ blendMode: this.blend });
    };
    $("lighting").onchange = () => {
      this.lighting = $("lighting").checked;
      this.discreteChange({ lighting: this.currentView().lighting });
    };
    $("dataset").onchange = () => this.switchDataset($("dataset").value);
    for (const [, control] of Object.entries(SETTINGS)) {
      const input = $(control.id);
      input.addEventListener(control.checkbox ? "change" : "input", () => {
        this.settings = this.readSettingsControls();
        this.stream.send({ type: "settings", settings: this.settings });
        writeUrlState(() => this.urlState());
      });
    }
    $("screenshot").onclick = () => this.screenshot();
    $("panel-toggle").onclick = () => {
      const panel = $("panel");
      panel.hidden = !panel.hidden;
      document.body.classList.toggle("panel-hidden", panel.hidden);
      $("panel-toggle").setAttribute("aria-expanded", String(!panel.hidden));
    };
  }

  // The checkbox shows the view's value, and takes edits only where it applies (linear).
  showPreintegration() {
    const box = $("preintegration");
    box.checked = this.preintegration;
    box.disabled = this.method !== "linear";
  }

  readSettingsControls() {
    const settings = {};
    for (const [key, control] of Object.entries(SETTINGS)) {
      const input = $(control.id);
      settings[key] = control.checkbox ? input.checked : control.parse(input.value);
      const output = document.querySelector(`output[for="${control.id}"]`);
      if (output) output.value = String(settings[key]);
    }
    return settings;
  }

  // Settings from a link: each one that is valid for its control; the rest keep their values.
  writeSettingsControls(settings) {
    for (const [key, control] of Object.entries(SETTINGS)) {
      const value = settings[key];
      const input = $(control.id);
      if (control.checkbox) {
        if (typeof value === "boolean") input.checked = value;
      } else if (Number.isFinite(value)) {
        input.value = String(value);
      }
    }
    this.settings = this.readSettingsControls();
  }

  async switchDataset(name) {
    try {
      if (!(await this.useDataset(name))) return; // a later choice wins
    } catch (e) {
      $("dataset").value = this.dataset;
      return this.showMessage("error", `Cannot open ${name}: ${e.message}`, 8000);
    }
    // The message carries the whole view; an edit still waiting was made on the old dataset.
    this.pendingView = null;
    this.stream.send({ type: "dataset", dataset: name, view: this.currentView() });
    this.stream.sendInteraction("end");
  }

  async screenshot() {
    const button = $("screenshot");
    button.disabled = true;
    try {
      const [width, height] = this.frames.viewport();
      let png = await this.api.renderPng({
        dataset: this.dataset, ...this.currentView(), size: [width, height],
        tolerance: this.settings.tauStill,
      });
      if (this.frames.mirrored) png = await mirroredPng(png); // as it is shown
      const link = document.createElement("a");
      link.href = URL.createObjectURL(png);
      link.download = `svr-${this.dataset}-${new Date().toISOString().replace(/[:.]/g, "-")}.png`;
      document.body.append(link);
      link.click();
      link.remove();
      setTimeout(() => URL.revokeObjectURL(link.href), 10000);
    } catch (e) {
      this.showMessage("error", `Screenshot failed: ${e.message}`, 8000);
    } finally {
      button.disabled = false;
    }
  }

  // ---- the stream's events ----

  // A viewport that changed while the hello was on its way went after it (Stream.isOpen).
  onReady(message) {
    this.refusedDatasets.clear();
    this.frames.resetSequence();
    this.frames.setMaxSide(message.limits?.maxImageSide ?? 4096);
    this.status.setVolume(message.volume);
    if (this.connectionMessage) this.hideMessage();
  }

  onText(message) {
    if (message.type === "error") this.showMessage("warning", `The server did not take an edit: ${message.message}`, 6000);
    else if (message.type === "notice") this.showMessage("info", message.message, 6000);
  }

  async onStreamState(s) {
    if (s.state !== "connecting") ++this.streamTurn;
    const turn = this.streamTurn;
    if (s.state === "connecting" && s.attempt === 0) this.status.setConnection("connecting");
    if (s.state === "retrying") {
      this.status.setConnection("disconnected");
      const seconds = Math.max(1, Math.round(s.delayMs / 1000));
      const up = await this.api.healthy();
      if (turn !== this.streamTurn) return; // connected (or closed again) while /healthz answered
      const text = up
        ? `The server refused the stream (too many sessions, or this page's origin is not allowed). Reconnecting in ${seconds} s (attempt ${s.attempt}).`
        : `Lost the connection to the server. Reconnecting in ${seconds} s (attempt ${s.attempt}); the view comes back as you left it.`;
      this.showMessage(up ? "warning" : "error", text, 0, true);
    }
    if (s.state === "refused") {
      this.status.setConnection("error");
      if (/token/i.test(s.reason)) {
        await this.askToken("The server refused the token.");
        return this.stream.restart();
      }
      if (/dataset/i.test(s.reason)) {
        // The server may have restarted with other data: the menu follows, and a dataset it
        // refused is not asked for again (a listed but unreadable one would loop).
        this.refusedDatasets.add(this.dataset);
        this.datasets = await this.loadDatasets();
        const next = this.datasets.find((d) => !this.refusedDatasets.has(d.name));
        if (next) {
          this.showMessage("error", `The server cannot open dataset "${this.dataset}" (${s.reason}); showing ${next.name}.`, 10000);
          await this.useDataset(next.name);
          this.showDatasets();
          return this.stream.restart();
        }
      }
      this.showMessage("error", `The server closed the stream: ${s.reason || `code ${s.code}`}. Reload the page to try again.`);
    }
  }

  // ---- the banner ----

  showMessage(kind, text, timeoutMs = 0, connection = false) {
    const banner = $("message");
    banner.dataset.kind = kind;
    banner.textContent = text;
    banner.hidden = false;
    this.connectionMessage = connection;
    clearTimeout(this.messageTimer);
    if (timeoutMs > 0) this.messageTimer = setTimeout(() => this.hideMessage(), timeoutMs);
  }

  hideMessage() {
    $("message").hidden = true;
    this.connectionMessage = false;
  }
}

const viewer = new Viewer();
viewer.start().catch((e) => viewer.showMessage("error", `The viewer could not start: ${e.message}`));
