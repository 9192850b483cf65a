// SPDX-License-Identifier: BSD-3-Clause
// The dexplan plan viewer (an ES module; docs/viewer.md). Every pose comes precomputed from
// the C++ side (the hand's forward kinematics, per display frame): this script only places
// meshes, plays the frames and draws the controls. World frame W is Z up, metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('dexplan-scene').textContent);
const frames = data.frames;
const numFrames = frames.length;
const fingerColors = [0xd9534f, 0x2f9e44, 0x1c7ed6, 0xf08c00, 0x9c36b5, 0x0b7285, 0x5c940d];

// ---------------------------------------------------------------- renderer, camera, lights
const canvas = document.getElementById('canvas');
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const world = new THREE.Scene();
world.background = new THREE.Color(0xf4f5f7);
const camera = new THREE.PerspectiveCamera(35, 1, 0.001, 20);
camera.up.set(0, 0, 1);
const hemi = new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6);
hemi.position.set(0, 0, 1);
world.add(hemi);
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.4, -0.6, 1.0);
world.add(sun);
const fill = new THREE.DirectionalLight(0xffffff, 0.5);
fill.position.set(-0.6, 0.5, 0.3);
world.add(fill);

function setPose(object, p, offset = 0) {
  object.position.set(p[offset], p[offset + 1], p[offset + 2]);
  object.quaternion.set(p[offset + 3], p[offset + 4], p[offset + 5], p[offset + 6]);
}

// ---------------------------------------------------------------- the object
// Face normals are shared across edges sharper than 30 degrees no more (creased shading), and
// faces are two-toned by the octant of their centroid so that a rotating sphere shows it.
function objectGeometry(vertices, triangles) {
  const numTriangles = triangles.length / 3;
  const faceNormals = new Float32Array(triangles.length);
  const vertexFaces = new Map();
  const a = new THREE.Vector3(), b = new THREE.Vector3(), c = new THREE.Vector3();
  const v = (i, out) => out.set(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
  for (let t = 0; t < numTriangles; ++t) {
    v(triangles[3 * t], a); v(triangles[3 * t + 1], b); v(triangles[3 * t + 2], c);
    const n = b.clone().sub(a).cross(c.clone().sub(a)).normalize();
    faceNormals.set([n.x, n.y, n.z], 3 * t);
    for (let k = 0; k < 3; ++k) {
      const i = triangles[3 * t + k];
      if (!vertexFaces.has(i)) vertexFaces.set(i, []);
      vertexFaces.get(i).push(t);
    }
  }
  const positions = new Float32Array(9 * numTriangles);
  const normals = new Float32Array(9 * numTriangles);
  const colors = new Float32Array(9 * numTriangles);
  const cosCrease = Math.cos(THREE.MathUtils.degToRad(30));
  const light = new THREE.Color(0xc9ced8), dark = new THREE.Color(0x7d8596);
  for (let t = 0; t < numTriangles; ++t) {
    const nt = new THREE.Vector3().fromArray(faceNormals, 3 * t);
    const centroid = new THREE.Vector3();
    for (let k = 0; k < 3; ++k) centroid.add(v(triangles[3 * t + k], a));
    const octant = (centroid.x > 0) ^ (centroid.y > 0) ^ (centroid.z > 0);
    const color = octant ? light : dark;
    for (let k = 0; k < 3; ++k) {
      const i = triangles[3 * t + k];
      const n = new THREE.Vector3();
      for (const f of vertexFaces.get(i)) {
        const nf = new THREE.Vector3().fromArray(faceNormals, 3 * f);
        if (nf.dot(nt) >= cosCrease) n.add(nf);
      }
      n.normalize();
      const o = 9 * t + 3 * k;
      positions.set([vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]], o);
      normals.set([n.x, n.y, n.z], o);
      colors.set([color.r, color.g, color.b], o);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(normals, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  return geometry;
}

const objectSize = data.object.size;
const objectGroup = new THREE.Group();
objectGroup.add(new THREE.Mesh(
  objectGeometry(data.object.vertices, data.object.triangles),
  new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.6, metalness: 0.0 })));
const objectAxes = new THREE.AxesHelper(0.45 * objectSize);
objectAxes.material.depthTest = false;
objectAxes.renderOrder = 2;
objectGroup.add(objectAxes);
world.add(objectGroup);

// ---------------------------------------------------------------- palm and fingers
const palm = new THREE.Mesh(
  new THREE.BoxGeometry(data.palm.size[0], data.palm.size[1], data.palm.size[2]),
  new THREE.MeshStandardMaterial({ color: 0x9aa3b2, roughness: 0.8 }));
setPose(palm, data.palm.X_WB);
world.add(palm);

const grid = new THREE.GridHelper(0.3, 30, 0xb8bec9, 0xd7dbe2);
grid.rotation.x = Math.PI / 2;
grid.position.z = data.palm.X_WB[2] - data.palm.size[2] / 2 - 1e-4;
world.add(grid);

// linkGroups[f][j]: the child link frame of joint j of finger f; its capsules are children.
const linkGroups = data.fingers.map((finger, f) => {
  const color = fingerColors[f % fingerColors.length];
  const material = new THREE.MeshStandardMaterial({ color, roughness: 0.5 });
  const groups = [];
  for (let j = 0; j < finger.joints; ++j) {
    const group = new THREE.Group();
    world.add(group);
    groups.push(group);
  }
  for (const capsule of finger.capsules) {
    const a = new THREE.Vector3().fromArray(capsule.a);
    const b = new THREE.Vector3().fromArray(capsule.b);
    const length = a.distanceTo(b);
    const mesh = new THREE.Mesh(new THREE.CapsuleGeometry(capsule.radius, length, 6, 16), material);
    mesh.position.copy(a).add(b).multiplyScalar(0.5);
    if (length > 0) {
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
    }
    groups[capsule.link].add(mesh);
  }
  const tip = new THREE.Mesh(new THREE.SphereGeometry(0.0025, 16, 8),
                             new THREE.MeshBasicMaterial({ color: 0x111111 }));
  tip.position.fromArray(finger.p_LT);
  groups[finger.joints - 1].add(tip);
  return groups;
});

// ---------------------------------------------------------------- contacts and friction cones
// A cone with its apex at the contact opening outward along the outward normal, half-angle
// atan(mu): the forces a fingertip may push with point into the object inside it. Cones and
// contact dots are drawn over everything else (no depth test): the fingertip that makes a
// contact would hide both.
const coneHeight = 0.22 * objectSize;
const coneGeometry = new THREE.ConeGeometry(coneHeight * Math.tan(data.friction_half_angle),
                                            coneHeight, 32, 1, true);
coneGeometry.translate(0, -coneHeight / 2, 0);  // apex at the origin, opening towards -y
const contactMarkers = data.fingers.map((finger, f) => {
  const color = fingerColors[f % fingerColors.length];
  const group = new THREE.Group();
  const dot = new THREE.Mesh(new THREE.SphereGeometry(0.003, 16, 8),
                             new THREE.MeshBasicMaterial({ color: 0x111111, depthTest: false }));
  dot.renderOrder = 4;
  group.add(dot);
  const cone = new THREE.Mesh(coneGeometry, new THREE.MeshBasicMaterial({
    color, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthWrite: false,
    depthTest: false }));
  cone.renderOrder = 3;
  cone.name = 'cone';
  group.add(cone);
  group.visible = false;
  world.add(group);
  return group;
});
let showCones = true;

// During a regrasp: where the relocating finger left (hollow ring) and where it lands (ring
// with a dot), in its colour; the object is still, so both are fixed in W.
function ringMarker(color, filled) {
  const group = new THREE.Group();
  const ring = new THREE.Mesh(new THREE.TorusGeometry(0.005, 0.0008, 8, 32),
                              new THREE.MeshBasicMaterial({ color, depthTest: false }));
  ring.renderOrder = 4;
  group.add(ring);
  if (filled) {
    const dot = new THREE.Mesh(new THREE.SphereGeometry(0.002, 12, 6),
                               new THREE.MeshBasicMaterial({ color, depthTest: false }));
    dot.renderOrder = 4;
    group.add(dot);
  }
  group.visible = false;
  world.add(group);
  return group;
}
const regraspFrom = ringMarker(0x111111, false);
const regraspTo = ringMarker(0x111111, true);
function showRegraspMarkers(step) {
  const on = step.type === 'regrasp';
  regraspFrom.visible = regraspTo.visible = on;
  if (!on) return;
  const f = data.fingers.findIndex((finger) => finger.name === step.finger);
  const color = fingerColors[f % fingerColors.length];
  for (const [marker, p] of [[regraspFrom, step.from], [regraspTo, step.to]]) {
    marker.position.fromArray(p);
    marker.children.forEach((m) => m.material.color.setHex(color));
    // the ring faces the camera well enough lying in the plane normal to the view direction
    marker.lookAt(camera.position);
  }
}

// ---------------------------------------------------------------- camera framing, controls
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = false;
{
  const box = new THREE.Box3();
  box.expandByObject(palm);
  const p = frames[0].X_WO;
  box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2] + objectSize));
  const center = new THREE.Vector3(p[0], p[1], p[2] - 0.2 * objectSize);
  const radius = box.getSize(new THREE.Vector3()).length() / 2;
  controls.target.copy(center);
  camera.position.copy(center).add(new THREE.Vector3(0.9, -1.3, 0.75).normalize()
                                        .multiplyScalar(2.6 * radius));
  camera.near = radius / 100;
  camera.far = radius * 100;
  controls.update();
}
let needsRender = true;
controls.addEventListener('change', () => {
  needsRender = true;
  if (regraspFrom.visible) {
    regraspFrom.lookAt(camera.position);
    regraspTo.lookAt(camera.position);
  }
});

function resize() {
  const width = Math.max(1, view.clientWidth), height = Math.max(1, view.clientHeight);
  renderer.setSize(width, height, false);
  camera.aspect = width / height;
  camera.updateProjectionMatrix();
  needsRender = true;
}
new ResizeObserver(resize).observe(view);
resize();

// ---------------------------------------------------------------- step list and eps plot
const stepList = document.getElementById('steps');
const stepItems = data.steps.map((step, s) => {
  const item = document.createElement('li');
  item.className = step.type;
  const kind = document.createElement('span');
  kind.className = 'kind';
  kind.textContent = step.type === 'regrasp' ? `regrasp ${step.finger} ` : 'transfer ';
  const eps = document.createElement('span');
  eps.className = 'eps';
  eps.textContent = step.eps_l1 === null ? '' : `ε ${step.eps_l1.toFixed(4)}`;
  item.append(kind, eps);
  item.addEventListener('click', () => seekTime(step.time_begin, s));
  stepList.appendChild(item);
  return item;
});

const plot = document.getElementById('plot');
const plotContext = plot.getContext('2d');
const epsValues = data.steps.map((s) => s.eps_l1).filter((e) => e !== null);
const epsMax = Math.max(1e-9, ...epsValues);
// The bars are drawn once into an offscreen canvas (a plan may have thousands of steps);
// each frame copies it and adds the cursor.
const plotLayout = { left: 44, right: 6, top: 8, bottom: 16 };
let plotBackground = null;
function drawPlotBackground(width, height, ratio) {
  const background = document.createElement('canvas');
  background.width = Math.round(width * ratio);
  background.height = Math.round(height * ratio);
  const g = background.getContext('2d');
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  const { left, right, top, bottom } = plotLayout;
  const x = (t) => left + (width - left - right) * (data.duration > 0 ? t / data.duration : 0);
  const y = (e) => height - bottom - (height - top - bottom) * (e / epsMax);
  g.strokeStyle = '#d0d5dd';
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(left, top); g.lineTo(left, height - bottom); g.lineTo(width - right, height - bottom);
  g.stroke();
  g.fillStyle = '#667085';
  g.font = '10px system-ui, sans-serif';
  g.textAlign = 'right';
  g.fillText(epsMax.toPrecision(2), left - 4, top + 8);
  g.fillText('0', left - 4, height - bottom);
  g.textAlign = 'left';
  g.fillText('0 s', left, height - 3);
  g.textAlign = 'right';
  g.fillText(`${data.duration.toFixed(1)} s`, width - right, height - 3);
  for (const step of data.steps) {
    if (step.eps_l1 === null) continue;
    const x0 = x(step.time_begin), x1 = Math.max(x(step.time_end), x0 + 1);
    g.fillStyle = step.type === 'regrasp' ? 'rgba(179, 84, 30, 0.35)' : 'rgba(47, 111, 219, 0.35)';
    g.fillRect(x0, y(step.eps_l1), x1 - x0, height - bottom - y(step.eps_l1));
    g.strokeStyle = '#2f6fdb';
    g.beginPath();
    g.moveTo(x0, y(step.eps_l1)); g.lineTo(x1, y(step.eps_l1));
    g.stroke();
  }
  return background;
}

// The plot's size is read when it changes, never while drawing a frame: reading it after the
// step list and time line changed would force a layout of the whole panel on every frame.
let plotSize = { width: plot.width, height: plot.height };
new ResizeObserver(() => {
  plotSize = { width: plot.clientWidth || plot.width, height: plot.clientHeight || plot.height };
  if (currentFrame >= 0) drawPlot(frames[currentFrame].t);
}).observe(plot);

function drawPlot(time) {
  const ratio = window.devicePixelRatio || 1;
  const { width, height } = plotSize;
  if (!plotBackground || plotBackground.width !== Math.round(width * ratio) ||
      plotBackground.height !== Math.round(height * ratio)) {
    plot.width = Math.round(width * ratio);
    plot.height = Math.round(height * ratio);
    plotBackground = drawPlotBackground(width, height, ratio);
  }
  const g = plotContext;
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.clearRect(0, 0, plot.width, plot.height);
  g.drawImage(plotBackground, 0, 0);
  g.setTransform(ratio, 0, 0, ratio, 0, 0);
  const { left, right, top, bottom } = plotLayout;
  const x = left + (width - left - right) * (data.duration > 0 ? time / data.duration : 0);
  g.strokeStyle = '#d9480f';
  g.lineWidth = 1.5;
  g.beginPath();
  g.moveTo(x, top); g.lineTo(x, height - bottom);
  g.stroke();
}

// ---------------------------------------------------------------- frames and playback
const slider = document.getElementById('slider');
slider.max = String(numFrames - 1);
const timeLabel = document.getElementById('time');
const playButton = document.getElementById('play');
let currentFrame = -1;
let currentStep = -1;
let playTime = 0;
let playing = false;
let speed = 1;

function frameAtTime(t) {
  if (numFrames < 2 || data.duration <= 0) return 0;
  return Math.max(0, Math.min(numFrames - 1, Math.round(t / data.duration * (numFrames - 1))));
}

function showFrame(i) {
  i = Math.max(0, Math.min(numFrames - 1, Math.round(i)));
  const frame = frames[i];
  setPose(objectGroup, frame.X_WO);
  frame.links.forEach((flat, f) => {
    linkGroups[f].forEach((group, j) => setPose(group, flat, 7 * j));
  });
  for (const marker of contactMarkers) marker.visible = false;
  const inward = new THREE.Vector3(), down = new THREE.Vector3(0, 1, 0);
  for (const c of frame.contacts) {
    const marker = contactMarkers[c[0]];
    marker.visible = true;
    marker.position.set(c[1], c[2], c[3]);
    // the cone opens along -y of its frame: put +y on the inward normal
    marker.quaternion.setFromUnitVectors(down, inward.set(c[4], c[5], c[6]));
    marker.getObjectByName('cone').visible = showCones;
  }
  currentFrame = i;
  if (String(i) !== slider.value) slider.value = String(i);
  if (frame.step !== currentStep) {
    if (currentStep >= 0) stepItems[currentStep].classList.remove('current');
    currentStep = frame.step;
    stepItems[currentStep].classList.add('current');
    scheduleStepScroll();
    showRegraspMarkers(data.steps[currentStep]);
  }
  const step = data.steps[frame.step];
  timeLabel.textContent = `t ${frame.t.toFixed(2)} / ${data.duration.toFixed(2)} s · frame ` +
    `${i + 1} / ${numFrames} · step ${frame.step + 1} / ${data.steps.length} ` +
    `(${step.type}${step.finger ? ' ' + step.finger : ''})`;
  drawPlot(frame.t);
  needsRender = true;
}

// Scrolling the highlighted step into view lays out the list, which is slow for long
// plans: at most five times a second, after the step changed.
let stepScrollPending = false;
function scheduleStepScroll() {
  if (stepScrollPending) return;
  stepScrollPending = true;
  setTimeout(() => {
    stepScrollPending = false;
    if (currentStep >= 0) stepItems[currentStep].scrollIntoView({ block: 'nearest' });
  }, 200);
}

function seekTime(t, step) {
  playTime = Math.max(0, Math.min(data.duration, t));
  let i = frameAtTime(playTime);
  // a step shorter than a frame interval has no frame of its own: show the nearest one
  if (step !== undefined && data.steps[step].first_frame >= 0) i = data.steps[step].first_frame;
  showFrame(i);
}

function setPlaying(on) {
  playing = on;
  if (on && currentFrame >= numFrames - 1) seekTime(0);
  playButton.textContent = playing ? 'Pause' : 'Play';
}

slider.addEventListener('input', () => {
  const i = Number(slider.value);
  playTime = frames[i].t;
  showFrame(i);
});
playButton.addEventListener('click', () => setPlaying(!playing));
document.getElementById('speed').addEventListener('change', (e) => {
  speed = Number(e.target.value);
});
document.getElementById('cones').addEventListener('change', (e) => {
  showCones = e.target.checked;
  showFrame(currentFrame);
});
window.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target.tagName !== 'BUTTON' && e.target.tagName !== 'SELECT') {
    e.preventDefault();
    setPlaying(!playing);
  }
});

let lastTick = performance.now();
function tick(now) {
  const dt = Math.min(0.1, (now - lastTick) / 1000);
  lastTick = now;
  if (playing) {
    playTime += dt * speed;
    if (playTime >= data.duration) {
      playTime = data.duration;
      setPlaying(false);
    }
    const i = frameAtTime(playTime);
    if (i !== currentFrame) showFrame(i);
  }
  if (needsRender) render();
  requestAnimationFrame(tick);
}

let renderedFrame = -1;
function render() {
  renderer.render(world, camera);
  renderedFrame = currentFrame;
  needsRender = false;
}

showFrame(0);
render();
requestAnimationFrame(tick);

// For tests and the console: the state of the page, read back from what is drawn.
window.dexplanViewer = {
  ready: true,
  revision: THREE.REVISION,
  frameCount: () => numFrames,
  frame: () => currentFrame,
  setFrame: (i) => { playTime = frames[Math.round(i)].t; showFrame(i); render(); },
  /// the frame last drawn on the canvas (drawing follows showing at the next animation frame)
  renderedFrame: () => (needsRender ? -1 : renderedFrame),
  /// the drawn object pose [x, y, z, qx, qy, qz, qw]
  objectPose: () => [...objectGroup.position.toArray(), ...objectGroup.quaternion.toArray()],
  currentStep: () => currentStep,
  /// the index of the highlighted entry of the step list, from the DOM
  highlightedStep: () => stepItems.findIndex((item) => item.classList.contains('current')),
  playing: () => playing,
  play: () => setPlaying(true),
  pause: () => setPlaying(false),
  visibleCones: () =>
    contactMarkers.filter((m) => m.visible && m.getObjectByName('cone').visible).length,
};
