// The orientation marker: the patient's axes as the camera sees them, red towards Right, green
// towards Anterior, blue towards Superior (Slicer's colours), with the letter of each end, so the
// user always knows which way the patient faces.

import { PATIENT_DIRECTIONS, cameraBasis, dot, patientToVolume } from "./camera.js";

const AXES = [
  { end: "R", opposite: "L", colour: "#ff5c5c" },
  { end: "A", opposite: "P", colour: "#3ecf6e" },
  { end: "S", opposite: "I", colour: "#4ea1ff" },
];

// mirrored: the picture is drawn flipped left-right (a left-handed scanner frame), so is the marker.
export function drawOrientationMarker(canvas, camera, directions, mirrored = false) {
  const dpr = window.devicePixelRatio || 1;
  const size = canvas.clientWidth || 84;
  if (canvas.width !== Math.round(size * dpr)) {
    canvas.width = Math.round(size * dpr);
    canvas.height = Math.round(size * dpr);
  }
  const g = canvas.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, size, size);
  const { dir, up, right } = cameraBasis(camera);
  const c = size / 2, r = size * 0.34;
  // Each axis end on screen; the far ones are drawn first so the near ones stay on top.
  const ends = [];
  for (const axis of AXES) {
    const v = patientToVolume(directions, PATIENT_DIRECTIONS[axis.end]);
    const x = dot(v, right) * (mirrored ? -1 : 1), y = -dot(v, up), depth = dot(v, dir);
    ends.push({ ...axis, x, y, depth, letter: axis.end, strong: true });
    ends.push({ ...axis, x: -x, y: -y, depth: -depth, letter: axis.opposite, strong: false });
  }
  ends.sort((a, b) => b.depth - a.depth);
  g.lineCap = "round";
  g.font = `bold ${Math.round(size * 0.15)}px system-ui, sans-serif`;
  g.textAlign = "center";
  g.textBaseline = "middle";
  for (const e of ends) {
    g.globalAlpha = e.strong ? 1 : 0.45;
    g.strokeStyle = e.colour;
    g.lineWidth = e.strong ? 3 : 1.5;
    g.beginPath();
    g.moveTo(c, c);
    g.lineTo(c + e.x * r, c + e.y * r);
    g.stroke();
    g.fillStyle = e.colour;
    g.fillText(e.letter, c + e.x * (r + size * 0.1), c + e.y * (r + size * 0.1));
  }
  g.globalAlpha = 1;
}
