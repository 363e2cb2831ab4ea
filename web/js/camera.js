// The camera (VTK convention, millimetres in the volume frame: the volume spans
// [0, dims × spacing]) and what the user does to it: orbit, pan, dolly, and the anatomical views
// from the dataset's orientation. Pure functions on plain objects
// {position, focalPoint, viewUp, viewAngle, parallelProjection, parallelScale}.

export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                a[0] * b[1] - a[1] * b[0]];
export const length = (a) => Math.hypot(a[0], a[1], a[2]);
export const normalize = (a) => {
  const n = length(a);
  return n > 0 ? scale(a, 1 / n) : [0, 0, 0];
};

// v rotated by `angle` radians about the unit `axis` (Rodrigues).
function rotate(v, axis, angle) {
  const c = Math.cos(angle), s = Math.sin(angle);
  return add(add(scale(v, c), scale(cross(axis, v), s)), scale(axis, dot(axis, v) * (1 - c)));
}

export function copyCamera(c) {
  return {
    position: c.position.slice(), focalPoint: c.focalPoint.slice(), viewUp: c.viewUp.slice(),
    viewAngle: c.viewAngle, parallelProjection: c.parallelProjection,
    parallelScale: c.parallelScale,
  };
}

// The camera's frame: unit direction of projection, up (orthogonalised) and right = dir × up.
export function cameraBasis(c) {
  const dir = normalize(sub(c.focalPoint, c.position));
  const right = normalize(cross(dir, c.viewUp));
  const up = cross(right, dir);
  return { dir, up, right };
}

// Orbit about the focal point, as VTK's trackball camera: a drag across the viewport's height
// turns the view by 180°. dx, dy in pixels, y down. The up vector turns with the camera, so the
// view never flips at the poles.
export function orbit(c, dx, dy, viewportHeight) {
  const radiansPerPixel = Math.PI / Math.max(1, viewportHeight);
  const { up, right } = cameraBasis(c);
  let offset = sub(c.position, c.focalPoint);
  let viewUp = up;
  // Azimuth about up: the scene follows the drag to the right.
  offset = rotate(offset, up, -dx * radiansPerPixel);
  // Elevation about right: dragging down lifts the camera, so the scene follows the drag down.
  const rightAfter = normalize(cross(normalize(scale(offset, -1)), up));
  offset = rotate(offset, rightAfter, -dy * radiansPerPixel);
  viewUp = rotate(viewUp, rightAfter, -dy * radiansPerPixel);
  const next = copyCamera(c);
  next.position = add(c.focalPoint, offset);
  next.viewUp = normalize(viewUp);
  return next;
}

// Millimetres per pixel at the focal point.
function worldPerPixel(c, viewportHeight) {
  const height = c.parallelProjection
    ? 2 * c.parallelScale
    : 2 * length(sub(c.position, c.focalPoint)) * Math.tan((c.viewAngle * Math.PI) / 360);
  return height / Math.max(1, viewportHeight);
}

// Pan: the point under the cursor stays under it. dx, dy in pixels, y down.
export function pan(c, dx, dy, viewportHeight) {
  const { up, right } = cameraBasis(c);
  const k = worldPerPixel(c, viewportHeight);
  const shift = add(scale(right, -dx * k), scale(up, dy * k));
  const next = copyCamera(c);
  next.position = add(c.position, shift);
  next.focalPoint = add(c.focalPoint, shift);
  return next;
}

// Dolly towards the focal point by `factor` (> 1 comes closer); orthographic views scale.
export function dolly(c, factor, minDistance) {
  const next = copyCamera(c);
  if (c.parallelProjection) {
    next.parallelScale = Math.max(1e-3, c.parallelScale / factor);
    return next;
  }
  const offset = sub(c.position, c.focalPoint);
  const distance = Math.max(minDistance, length(offset) / factor);
  next.position = add(c.focalPoint, scale(normalize(offset), distance));
  return next;
}

// Patient directions in LPS (the scanner frame of the dataset's `directions`).
const LPS = {
  L: [1, 0, 0], R: [-1, 0, 0], P: [0, 1, 0], A: [0, -1, 0], S: [0, 0, 1], I: [0, 0, -1],
};

// Where the eye goes and which way is up, for each anatomical view: A looks at the patient's
// face (their left on the image's right), S looks down with anterior up, as in Slicer.
const VIEWS = {
  A: { eye: "A", up: "S" }, P: { eye: "P", up: "S" },
  L: { eye: "L", up: "S" }, R: { eye: "R", up: "S" },
  S: { eye: "S", up: "A" }, I: { eye: "I", up: "A" },
};

function invert3(m) {
  const [a, b, c] = m;
  const det = dot(a, cross(b, c));
  if (!Number.isFinite(det) || Math.abs(det) < 1e-12) return null;
  // The inverse's columns are the cross products of the rows over the determinant.
  const r0 = scale(cross(b, c), 1 / det), r1 = scale(cross(c, a), 1 / det),
        r2 = scale(cross(a, b), 1 / det);
  return [[r0[0], r1[0], r2[0]], [r0[1], r1[1], r2[1]], [r0[2], r1[2], r2[2]]];
}

// Three rows of three finite numbers (the description's `directions`, or whatever a server sent).
const validDirections = (d) => Array.isArray(d) && d.length === 3 &&
  d.every((r) => Array.isArray(r) && r.length === 3 && r.every(Number.isFinite));

// A patient direction (LPS) in the volume frame. Row i of `directions` is the LPS direction of
// volume axis i, so w = Σ v_i d_i and v = (Dᵀ)⁻¹ w; a missing or singular matrix is the identity.
export function patientToVolume(directions, lps) {
  const ok = validDirections(directions);
  const d = ok ? directions : [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  const transpose = [[d[0][0], d[1][0], d[2][0]], [d[0][1], d[1][1], d[2][1]],
                     [d[0][2], d[1][2], d[2][2]]];
  const inverse = invert3(transpose);
  if (!inverse) return normalize(lps);
  return normalize([dot(inverse[0], lps), dot(inverse[1], lps), dot(inverse[2], lps)]);
}

// The camera for anatomical view `key` (A, P, L, R, S, I) of a volume of `extent` mm, keeping
// the current distance and projection, looking at the volume's centre.
export function anatomicalView(c, key, description) {
  const view = VIEWS[key];
  if (!view) return c;
  const extent = description.extent;
  const centre = scale(extent, 0.5);
  const toEye = patientToVolume(description.directions, LPS[view.eye]);
  const up = patientToVolume(description.directions, LPS[view.up]);
  const distance = length(sub(c.position, c.focalPoint)) || length(extent) * 2;
  const next = copyCamera(c);
  next.focalPoint = centre;
  next.position = add(centre, scale(toEye, distance));
  next.viewUp = up;
  return next;
}

// True when the scanner frame is left-handed (det(directions) < 0): the volume frame's picture
// is then the patient's mirror image (FrameView.setMirrored).
export function isMirrored(directions) {
  return validDirections(directions) && dot(directions[0], cross(directions[1], directions[2])) < 0;
}

export const PATIENT_DIRECTIONS = LPS;

// A camera from untrusted JSON (a URL), or null: every field present, finite and one the server
// takes. It checks in float32 (render/camera.cpp): a hello it refuses gets no ready, and the
// viewer would wait on it at every reload of the link. Coordinates stay within 1e9 mm (kMaxX)
// so their squares fit a float; the sine between viewUp and the view direction has a margin
// over the server's 1e-4.
const MAX_COORDINATE = 1e9;
export function validCamera(c) {
  const vec = (v) => Array.isArray(v) && v.length === 3 &&
                     v.every((x) => Number.isFinite(x) && Math.abs(x) <= MAX_COORDINATE);
  if (!c || !vec(c.position) || !vec(c.focalPoint) || !vec(c.viewUp)) return null;
  const [position, focalPoint, viewUp] = [c.position, c.focalPoint, c.viewUp].map((v) => v.map(Math.fround));
  const dir = sub(focalPoint, position);
  if (!(length(dir) >= 1e-6) || !(length(viewUp) >= 1e-6)) return null;
  if (!(length(cross(normalize(dir), normalize(viewUp))) > 1e-3)) return null;
  const angle = Number.isFinite(c.viewAngle) && Math.fround(c.viewAngle) > 0 && Math.fround(c.viewAngle) < 180
    ? c.viewAngle : 30;
  const scaleOk = Number.isFinite(c.parallelScale) && Math.fround(c.parallelScale) > 0 &&
                  c.parallelScale <= MAX_COORDINATE;
  return {
    position: c.position.slice(), focalPoint: c.focalPoint.slice(), viewUp: c.viewUp.slice(),
    viewAngle: angle, parallelProjection: c.parallelProjection === true,
    parallelScale: scaleOk ? c.parallelScale : 100,
  };
}
