// The live view's state, what tests read back (window.armtwinState), the quaternion helpers and
// the page's history of points. The first of the page's scripts: the others use what it defines.
'use strict';
const CHART_WINDOW_S = 20;     // plotted span, ending at the frame shown [s]
const CHART_POINTS = 400;      // points per plotted line at most
const CHART_MS = 250;          // plots redrawn this often while live [ms]
const HISTORY_MAX = 60000;     // points the page keeps; thinned by two when full
const HISTORY_STEP_S = 0.01;   // spacing of the points kept at first [s]
const STALE_S = 2;             // no new frame for this long: shown as stale [s]
const DEG = 180 / Math.PI;

const $ = (id) => document.getElementById(id);

// What tests read back: counts, the newest frame, and the pose applied to the three.js objects.
const state = window.armtwinState = {
  frames_received: 0, first_index: null, last_index: null, last_time_s: null,
  upper_q: null, fore_q: null, has_truth: false,
  events: { points: 0, status: 0, end: 0 }, stream: 'connecting', status_loaded: false,
  paused: false, history_points: 0, history_step_s: HISTORY_STEP_S,
  arm: { loaded: false, available: null, links: 0, meshes: 0 },
  pose: null, charts: { updates: 0, joint_points: 0, error_points: 0, health_points: 0 },
  image_id: 0, errors: [],
  align_heading: false, heading_alignment_deg: null,
};

function showError(e) {
  const msg = String((e && e.message) || e);
  state.errors.push(msg);
  $('error').textContent = msg;
}
window.addEventListener('error', (ev) => showError(ev.message));
window.addEventListener('unhandledrejection', (ev) => showError(ev.reason));

// ---------------------------------------------------------------- quaternions (w, x, y, z)
function qmul(a, b) {
  return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
}
const qconj = (q) => [q[0], -q[1], -q[2], -q[3]];
// Rotation angle between two attitudes [deg].
function qangle_deg(a, b) {
  const d = Math.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2 * Math.acos(Math.min(1, d)) * DEG;
}
const toThree = (q) => new THREE.Quaternion(q[1], q[2], q[3], q[0]);
const fromThree = (q) => [q.w, q.x, q.y, q.z];

// ---------------------------------------------------------------- history
// Column arrays, oldest first. Points come at the device's rate; one is kept when it is at
// least `step` after the last kept one, and the newest always stands in the last slot.
const H = { index: [], t: [], elbow: [], pron: [], carry: [], paper: [], qU: [], qF: [],
            qUt: [], qFt: [], elbowT: [], pronT: [], errU: [], errF: [], errElbow: [] };
let step = HISTORY_STEP_S, lastKeptT = -Infinity, lastIsProvisional = false;
const healthH = { t: [], rate: [], linkErrors: [], upperFlags: [], foreFlags: [] };

function historyCols() { return Object.values(H); }

function clearHistory() {
  for (const c of historyCols()) c.length = 0;
  for (const c of Object.values(healthH)) c.length = 0;
  step = HISTORY_STEP_S; lastKeptT = -Infinity; lastIsProvisional = false;
  state.frames_received = 0; state.first_index = state.last_index = state.last_time_s = null;
}

function thin() {
  for (const c of historyCols()) {
    let j = 0;
    for (let i = 0; i < c.length; i += 2) c[j++] = c[i];
    c.length = j;
  }
  step *= 2;
  state.history_step_s = step;
}

function pushPoint(p, k) {
  const qUt = p.q_WU_true ? p.q_WU_true[k] : null, qFt = p.q_WF_true ? p.q_WF_true[k] : null;
  const eT = p.elbow_flexion_true_deg ? p.elbow_flexion_true_deg[k] : null;
  const row = [p.first + k, p.t_s[k], p.elbow_flexion_deg[k], p.pronation_deg[k], p.carrying_deg[k],
               p.elbow_flexion_paper_deg[k], p.q_WU[k], p.q_WF[k], qUt, qFt, eT,
               p.pronation_true_deg ? p.pronation_true_deg[k] : null,
               qUt ? qangle_deg(p.q_WU[k], qUt) : null, qFt ? qangle_deg(p.q_WF[k], qFt) : null,
               eT === null ? null : p.elbow_flexion_deg[k] - eT];
  const cols = historyCols();
  const t = row[1];
  if (lastIsProvisional) for (const c of cols) c.pop();
  for (let i = 0; i < cols.length; ++i) cols[i].push(row[i]);
  lastIsProvisional = t - lastKeptT < step;
  if (!lastIsProvisional) lastKeptT = t;
  if (H.t.length > HISTORY_MAX) thin();
}
