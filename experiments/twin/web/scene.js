// The live view's 3D arm (three.js): the scene, the two arms built from the URDF (/api/arm.json),
// the pose of the frame shown, and pausing and scrubbing through the history.
'use strict';
// ---------------------------------------------------------------- the 3D view
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xeef1f4);
view.insertBefore(renderer.domElement, view.firstChild);
const scene = new THREE.Scene();
// W: x along the arm's zero pose, z up (README "Frames and units").
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
camera.up.set(0, 0, 1);
camera.position.set(0.3, -1.45, 0.5);
const controls = new THREE.OrbitControls(camera, renderer.domElement);
controls.target.set(0.15, 0, -0.1);
controls.enableDamping = false;
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.85));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(0.5, -1, 2);
scene.add(sun);
const grid = new THREE.GridHelper(2, 20, 0xb8c0c8, 0xd5dae0);
grid.rotation.x = Math.PI / 2;  // into the x-y plane
grid.position.z = -0.6;
scene.add(grid);
const axes = new THREE.AxesHelper(0.15);  // W: x red, y green, z blue
axes.position.set(-0.25, 0.25, -0.6);
scene.add(axes);
let dirty = true;
controls.addEventListener('change', () => { dirty = true; });

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  dirty = true;
}
window.addEventListener('resize', resize);
resize();

function frame() {
  if (dirty) { renderer.render(scene, camera); dirty = false; state.renders = (state.renders || 0) + 1; }
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);

// Two arms from the same URDF: the estimate (solid, or a translucent ghost when the truth is
// known) and the truth (solid, only from a source that knows it).
let arm = null;
const models = {};

function visualMesh(v, material) {
  const g = v.querySelector('geometry');
  let geom = null, fix = new THREE.Matrix4();
  const c = g && g.querySelector('cylinder'), b = g && g.querySelector('box'),
        s = g && g.querySelector('sphere');
  if (c) {
    geom = new THREE.CylinderGeometry(+c.getAttribute('radius'), +c.getAttribute('radius'),
                                      +c.getAttribute('length'), 24);
    fix.makeRotationX(Math.PI / 2);  // three's cylinder runs along y, URDF's along z
  } else if (b) {
    const [x, y, z] = b.getAttribute('size').trim().split(/\s+/).map(Number);
    geom = new THREE.BoxGeometry(x, y, z);
  } else if (s) {
    geom = new THREE.SphereGeometry(+s.getAttribute('radius'), 20, 14);
  } else {
    return null;  // meshes are not drawn
  }
  const mesh = new THREE.Mesh(geom, material);
  const o = v.querySelector('origin');
  const xyz = (o && o.getAttribute('xyz') || '0 0 0').trim().split(/\s+/).map(Number);
  const rpy = (o && o.getAttribute('rpy') || '0 0 0').trim().split(/\s+/).map(Number);
  const m = new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(rpy[0], rpy[1], rpy[2], 'ZYX'));
  m.setPosition(new THREE.Vector3(xyz[0], xyz[1], xyz[2]));
  mesh.matrixAutoUpdate = false;
  mesh.matrix.copy(m.multiply(fix));
  return mesh;
}

function buildModel(name, material, nodeMaterial) {
  const segs = { world: new THREE.Group(), upper_arm: new THREE.Group(), forearm: new THREE.Group() };
  const root = new THREE.Group();
  root.name = name;
  for (const g of Object.values(segs)) root.add(g);
  const doc = new DOMParser().parseFromString(arm.urdf, 'application/xml');
  let meshes = 0;
  for (const link of doc.querySelectorAll('robot > link')) {
    const info = arm.links[link.getAttribute('name')];
    if (!info) continue;
    const holder = new THREE.Group();
    holder.position.fromArray(info.p_m);
    holder.quaternion.copy(toThree(info.q_wxyz));
    for (const v of link.querySelectorAll('visual')) {
      const mesh = visualMesh(v, material);
      if (mesh) { holder.add(mesh); ++meshes; }
    }
    segs[info.segment].add(holder);
  }
  // The nodes, where they sit: a small box at each sensor frame.
  for (const seg of ['upper_arm', 'forearm']) {
    const site = arm.sites[seg];
    const box = new THREE.Mesh(new THREE.BoxGeometry(0.05, 0.035, 0.015), nodeMaterial);
    box.position.fromArray(site.p_m);
    box.position.z += seg === 'upper_arm' ? 0.05 : 0.04;
    box.quaternion.copy(toThree(site.q_BS_wxyz));
    segs[seg].add(box);
  }
  const shoulder = new THREE.Mesh(new THREE.SphereGeometry(0.055, 20, 14), material);
  shoulder.position.fromArray(arm.shoulder_W_m);
  segs.world.add(shoulder);
  scene.add(root);
  return { root, segs, meshes };
}

async function loadArm() {
  const r = await fetch('/api/arm.json', { cache: 'no-store' });
  if (!r.ok) throw new Error('/api/arm.json: HTTP ' + r.status);
  arm = await r.json();
  state.arm.available = !!arm.available;
  if (!arm.available) { $('view-note').textContent = 'no arm model given to the twin'; return; }
  models.estimate = buildModel('estimate',
    new THREE.MeshStandardMaterial({ color: 0x3b82f6, roughness: 0.6, metalness: 0.0 }),
    new THREE.MeshStandardMaterial({ color: 0x15803d, roughness: 0.5 }));
  models.truth = buildModel('truth',
    new THREE.MeshStandardMaterial({ color: 0xe8b98f, roughness: 0.7 }),
    new THREE.MeshStandardMaterial({ color: 0x166534, roughness: 0.5 }));
  models.truth.root.visible = false;
  state.arm.loaded = true;
  state.arm.links = Object.keys(arm.links).length;
  state.arm.meshes = models.estimate.meshes;
  showViewNote();
  showLegend(false);
  dirty = true;
  showShown();
}

// `armtwin twin --align-heading`: the turn about the vertical the server took from the held zero
// pose (/api/status heading_alignment_deg). Both arms are drawn turned by it, as the MuJoCo
// picture and mirror.csv are; the attitudes in the history stay as received.
let headingQ = [1, 0, 0, 0];
function setHeadingAlignment(asked, deg) {
  const d = deg === null || deg === undefined ? null : Number(deg);
  if (asked === state.align_heading && d === state.heading_alignment_deg) return;
  state.align_heading = asked;
  state.heading_alignment_deg = d;
  const half = (d || 0) / DEG / 2;
  headingQ = [Math.cos(half), 0, 0, Math.sin(half)];
  showViewNote();
  showShown();
}

function showViewNote() {
  if (!state.arm.loaded) return;
  const d = state.heading_alignment_deg;
  $('view-note').textContent = arm.urdf_path + (d !== null
    ? ' · turned ' + d.toFixed(1) + '° about the vertical (--align-heading)'
    : state.align_heading ? ' · --align-heading: hold the zero pose' : '');
}

function showLegend(truth) {
  $('legend').innerHTML = truth
    ? '<span style="background:#e8b98f"></span>truth<span style="background:#3b82f6;opacity:.45"></span>estimate'
    : '<span style="background:#3b82f6"></span>estimate';
}

function setEstimateLook(ghost) {
  models.estimate.root.traverse((o) => {
    if (!o.material) return;
    o.material.transparent = ghost;
    o.material.opacity = ghost ? 0.45 : 1;
    o.material.depthWrite = !ghost;
    o.material.needsUpdate = true;
  });
}

// A segment's attitude from its node's: q_WB = q_WS * q_BS^-1; the forearm hangs at the elbow.
function poseModel(m, qU_WS, qF_WS) {
  const qU = qmul(qU_WS, qconj(arm.sites.upper_arm.q_BS_wxyz));
  const qF = qmul(qF_WS, qconj(arm.sites.forearm.q_BS_wxyz));
  const shoulder = new THREE.Vector3().fromArray(arm.shoulder_W_m);
  m.segs.upper_arm.position.copy(shoulder);
  m.segs.upper_arm.quaternion.copy(toThree(qU));
  const elbow = new THREE.Vector3().fromArray(arm.elbow_U_m).applyQuaternion(toThree(qU)).add(shoulder);
  m.segs.forearm.position.copy(elbow);
  m.segs.forearm.quaternion.copy(toThree(qF));
  m.root.updateMatrixWorld(true);
}

function worldQuat(obj) { return fromThree(obj.getWorldQuaternion(new THREE.Quaternion())); }

let ghostShown = null;
function applyPose(i) {
  const qU = H.qU[i], qF = H.qF[i], qUt = H.qUt[i], qFt = H.qFt[i];
  const truth = !!(qUt && qFt);
  const pose = { index: H.index[i], t_s: H.t[i], upper_q_WS: qU, fore_q_WS: qF,
                 heading_alignment_deg: state.heading_alignment_deg,
                 upper_q_WB: null, fore_q_WB: null, elbow_W_m: null, truth: null };
  if (state.arm.loaded) {
    poseModel(models.estimate, qmul(headingQ, qU), qmul(headingQ, qF));
    pose.upper_q_WB = worldQuat(models.estimate.segs.upper_arm);
    pose.fore_q_WB = worldQuat(models.estimate.segs.forearm);
    pose.elbow_W_m = models.estimate.segs.forearm.getWorldPosition(new THREE.Vector3()).toArray();
    const withGhost = truth && $('show-ghost').checked;
    models.truth.root.visible = withGhost;
    if (withGhost) {
      poseModel(models.truth, qmul(headingQ, qUt), qmul(headingQ, qFt));
      pose.truth = { upper_q_WS: qUt, fore_q_WS: qFt,
                     upper_q_WB: worldQuat(models.truth.segs.upper_arm),
                     fore_q_WB: worldQuat(models.truth.segs.forearm) };
    }
    if (ghostShown !== withGhost) { setEstimateLook(withGhost); showLegend(withGhost); ghostShown = withGhost; }
    dirty = true;
  }
  state.pose = pose;
  $('elbow-value').textContent = H.elbow[i].toFixed(1);
  $('pronation-value').textContent = H.pron[i].toFixed(1);
  $('carrying-value').textContent = H.carry[i].toFixed(1);
}

// ---------------------------------------------------------------- pause and scrub
let shownI = -1;  // history slot shown while paused
const scrub = $('scrub'), pauseButton = $('pause');

function setPaused(p) {
  state.paused = p;
  pauseButton.textContent = p ? 'Live' : 'Pause';
  if (p && shownI < 0) shownI = H.t.length - 1;
  if (!p) shownI = -1;
  showShown();
  drawCharts();
  showState();
}

function showShown() {
  const n = H.t.length;
  scrub.max = Math.max(0, n - 1);
  if (n === 0) return;
  const i = state.paused ? Math.min(Math.max(shownI, 0), n - 1) : n - 1;
  scrub.value = i;
  applyPose(i);
  $('shown').textContent = (state.paused ? 'paused at ' : 'live, ') + H.t[i].toFixed(2) + ' s';
}

pauseButton.addEventListener('click', () => setPaused(!state.paused));
scrub.addEventListener('input', () => {
  if (!state.paused) setPaused(true);
  shownI = Number(scrub.value);
  showShown();
  drawCharts();
});
$('show-ghost').addEventListener('change', () => showShown());
document.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); setPaused(!state.paused); }
});
// Thinning moves the slots: the one shown is found again by its time.
function shownTime() { return state.paused && shownI >= 0 && shownI < H.t.length ? H.t[shownI] : null; }
function findTime(t) {
  let lo = 0, hi = H.t.length - 1;
  while (lo < hi) { const mid = (lo + hi) >> 1; if (H.t[mid] < t) lo = mid + 1; else hi = mid; }
  return lo;
}
