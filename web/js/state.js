// The whole view in the URL's fragment, as Neuroglancer keeps its state: dataset, camera,
// transfer function, clip box, method, blend mode, pre-integration, settings and lighting, so a link reopens the same view. The
// fragment never reaches the server (no proxy log sees it) and never holds the token.
//   #dataset=cranium&method=linear&blend=maximum&preintegration=1&camera={...}&tf={...}&clip={...}&settings={...}&lighting=1

const JSON_KEYS = ["camera", "tf", "clip", "settings"];
const WRITE_DELAY_MS = 250; // history.replaceState is rate-limited by browsers

let writeTimer = 0;

// The state in the current URL; fields that are absent or do not parse are left out (the
// caller keeps its defaults for them) and named in `problems`.
export function readUrlState(hash = location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ""));
  const state = {};
  const problems = [];
  for (const [key, value] of params) {
    if (JSON_KEYS.includes(key)) {
      try {
        state[key] = JSON.parse(value);
      } catch {
        problems.push(key);
      }
    } else if (key === "dataset" || key === "method" || key === "blend") {
      state[key] = value;
    } else if (key === "lighting" || key === "preintegration") {
      state[key] = value !== "0";
    }
  }
  return { state, problems };
}

export function encodeUrlState(state) {
  const params = new URLSearchParams();
  if (state.dataset) params.set("dataset", state.dataset);
  if (state.method) params.set("method", state.method);
  if (state.blend && state.blend !== "composite") params.set("blend", state.blend);
  if (state.preintegration) params.set("preintegration", "1");
  // No box is the default: a link without one opens the whole volume.
  for (const key of JSON_KEYS)
    if (state[key] !== undefined && state[key] !== null) params.set(key, JSON.stringify(state[key]));
  if (state.lighting !== undefined) params.set("lighting", state.lighting ? "1" : "0");
  return "#" + params.toString();
}

// Writes the state into the URL soon (the last call within WRITE_DELAY_MS wins), without
// adding a history entry per camera move.
export function writeUrlState(getState) {
  clearTimeout(writeTimer);
  writeTimer = setTimeout(() => {
    const hash = encodeUrlState(getState());
    if (hash !== location.hash) history.replaceState(null, "", hash);
  }, WRITE_DELAY_MS);
}
