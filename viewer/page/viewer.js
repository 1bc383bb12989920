// The cyclik path viewer, run after three.js (THREE) and OrbitControls are defined. It reads the
// page's data (written by viewer/src/viewer_page.cpp): shapes of the robot with their pose at each
// animation frame, meshes, obstacles, goal frames, the tool's trace, coloured points. ?t=F (0 to 1) shows the path
// at that fraction, paused; without it the animation plays once (Play again from the start).

const data = JSON.parse(document.getElementById("cyclik-data").textContent);
const status = document.getElementById("status");
const container = document.getElementById("view");
const slider = document.getElementById("slider");
const label = document.getElementById("label");
const playButton = document.getElementById("play");
let tick = null;  // the animation loop, below
document.getElementById("title").textContent = data.title + " (" + data.robot + ")";
document.title = data.title;

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // robots are z-up
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(container.clientWidth, container.clientHeight);
container.appendChild(renderer.domElement);
const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight,
                                           0.01, 1000);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 2.0);
sun.position.set(2, -3, 5);
scene.add(sun);

function meshGeometry(mesh) {
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.Float32BufferAttribute(mesh.vertices, 3));
  g.setIndex(mesh.triangles);
  const flat = g.toNonIndexed();  // flat shading of coarse collision meshes
  flat.computeVertexNormals();
  return flat;
}
const meshes = data.meshes.map(meshGeometry);

function geometry(shape) {
  switch (shape.type) {
    case "box": return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case "sphere": return new THREE.SphereGeometry(shape.radius, 32, 16);
    case "cylinder": {  // URDF cylinders lie along z, three.js ones along y
      const g = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32);
      g.rotateX(Math.PI / 2);
      return g;
    }
    case "mesh": return meshes[shape.mesh];
  }
  throw new Error("unknown shape type " + shape.type);
}

function place(object, pose, offset) {
  const o = offset || 0;
  object.position.set(pose[o], pose[o + 1], pose[o + 2]);
  object.quaternion.set(pose[o + 3], pose[o + 4], pose[o + 5], pose[o + 6]);
}

// The robot: one object per shape, coloured by link.
const palette = [0xe8812e, 0x9aa3ad, 0x4f86c6, 0xd9b44a, 0x7aa35a, 0xb06fb0];
const linkColor = {};
const robot = data.shapes.map(function (shape) {
  if (!(shape.link in linkColor)) {
    linkColor[shape.link] = palette[Object.keys(linkColor).length % palette.length];
  }
  const material = new THREE.MeshStandardMaterial({ color: linkColor[shape.link],
                                                    roughness: 0.55, metalness: 0.1 });
  const object = new THREE.Mesh(geometry(shape), material);
  scene.add(object);
  return object;
});

// The obstacles, translucent.
const obstacleMaterial = new THREE.MeshStandardMaterial({ color: 0x6b7f99, roughness: 0.8,
  transparent: true, opacity: 0.55, side: THREE.DoubleSide });
data.obstacles.forEach(function (shape) {
  const object = new THREE.Mesh(geometry(shape), obstacleMaterial);
  place(object, shape.pose);
  scene.add(object);
});

// Goal frames and the moving tool frame as axes (x red, y green, z blue).
const axisLength = Math.max(0.05, 0.12 * data.length);
data.goals.forEach(function (pose) {
  const axes = new THREE.AxesHelper(axisLength);
  place(axes, pose);
  scene.add(axes);
});
const tool = new THREE.AxesHelper(0.6 * axisLength);
scene.add(tool);

// Coloured points (a reachability map's voxels, `cyclik view --reach`), squares of their size.
if (data.points && data.points.positions.length > 0) {
  const pointGeometry = new THREE.BufferGeometry();
  pointGeometry.setAttribute("position", new THREE.Float32BufferAttribute(data.points.positions, 3));
  pointGeometry.setAttribute("color", new THREE.Float32BufferAttribute(data.points.colours, 3));
  scene.add(new THREE.Points(pointGeometry, new THREE.PointsMaterial(
    { size: data.points.size, vertexColors: true, transparent: true, opacity: 0.6 })));
}

// The tool's trace through every state of the path.
const traceGeometry = new THREE.BufferGeometry();
traceGeometry.setAttribute("position", new THREE.Float32BufferAttribute(data.trace, 3));
scene.add(new THREE.Line(traceGeometry, new THREE.LineBasicMaterial({ color: 0xd62728 })));

// A ground grid at z = 0 and the camera on everything at the first frame.
const frames = data.frames.length;
function showFrame(i) {
  const f = data.frames[i];
  robot.forEach(function (object, s) { place(object, f, 7 * s); });
  place(tool, data.tips[i]);
}
showFrame(0);
const box = new THREE.Box3().setFromObject(scene);
box.expandByPoint(new THREE.Vector3(0, 0, 0));
const center = box.getCenter(new THREE.Vector3());
const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.2);
const grid = new THREE.GridHelper(2 * Math.ceil(size), 2 * Math.ceil(size) * 4, 0xb0b4ba, 0xd4d7db);
grid.rotateX(Math.PI / 2);
scene.add(grid);
camera.position.copy(center).add(new THREE.Vector3(0.75, -1.0, 0.6).normalize().multiplyScalar(1.1 * size));
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(center);
controls.update();

// Animation: play/pause, the slider, ?t=.
let frame = 0, playing = false, last = null, clock = 0;
slider.max = String(frames - 1);
function render() {
  showFrame(frame);
  slider.value = String(frame);
  label.textContent = "state " + (frames > 1 ? Math.round(frame * (data.states - 1) / (frames - 1)) : 0) +
                      " / " + (data.states - 1);
  renderer.render(scene, camera);
}
function setPlaying(p) {
  const resume = p && !playing;
  playing = p;
  playButton.textContent = p ? "Pause" : "Play";
  last = null;
  if (resume) requestAnimationFrame(tick);  // the loop runs only while playing
}
playButton.addEventListener("click", function () {
  if (!playing && frame === frames - 1) { frame = 0; clock = 0; }
  setPlaying(!playing);
});
slider.addEventListener("input", function () {
  setPlaying(false);
  frame = Number(slider.value);
  clock = frames > 1 ? frame / (frames - 1) * data.duration : 0;
  render();
});
controls.addEventListener("change", render);
window.addEventListener("resize", function () {
  camera.aspect = container.clientWidth / container.clientHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(container.clientWidth, container.clientHeight);
  render();
});
const t = new URLSearchParams(window.location.search).get("t");
if (t !== null) {
  const fraction = Math.min(1, Math.max(0, Number(t) || 0));
  frame = Math.round(fraction * (frames - 1));
  clock = fraction * data.duration;
}
tick = function (now) {
  if (!playing) return;
  if (frames > 1) {
    if (last !== null) clock += (now - last) / 1000;
    last = now;
    frame = Math.min(frames - 1, Math.round(Math.min(clock, data.duration) / data.duration * (frames - 1)));
    render();
  }
  if (frames > 1 && clock < data.duration) {
    requestAnimationFrame(tick);
  } else {
    setPlaying(false);
  }
};
render();
if (status.dataset.state !== "error") {
  status.dataset.state = "ok";
  status.textContent = "ok: " + data.shapes.length + " shapes, " + frames + " frames, frame " + frame;
}
if (t === null) setPlaying(true);
