// lsmap pick: the page. Draws the engine's own indexed buffers of M1 and M2
// (so three.js face ids are the engine's face ids), turns clicks into landmark
// pairs (a face and barycentric weights, or a vertex), and asks the server to
// save, load and bake them. See docs/picker.md.
import * as THREE from 'three';
import { OrbitControls } from '/OrbitControls.js';

const $ = (sel) => document.querySelector(sel);

const state = {
  info: null,
  meshes: {},           // 1, 2: {positions: Float32Array, indices: Uint32Array}
  pairs: [],            // wire format: {src: {vertex} | {face, w}, dst: ..., name?}
  pending: { src: null, dst: null },
  bake: null,           // last /api/bake answer, decoded
};

// ---------------------------------------------------------------- helpers

function setStatus(text, kind = 'info') {
  const s = $('#status');
  s.textContent = text;
  s.dataset.state = kind;
}

// The session token of the URL lsmap pick printed; every API call carries it.
const TOKEN = new URLSearchParams(location.search).get('token') || '';

async function api(path, body) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', 'X-Lsmap-Token': TOKEN },
    body: JSON.stringify(body),
  });
  const answer = await res.json().catch(() => ({ error: `HTTP ${res.status}` }));
  if (!res.ok) throw new Error(answer.error || `HTTP ${res.status}`);
  return answer;
}

function decodeFloat32(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}

async function fetchMesh(which) {
  const res = await fetch(`/api/mesh/${which}`, { headers: { 'X-Lsmap-Token': TOKEN } });
  if (!res.ok) throw new Error(`mesh ${which}: HTTP ${res.status}`);
  const buf = await res.arrayBuffer();
  const dv = new DataView(buf);
  const magic = String.fromCharCode(dv.getUint8(0), dv.getUint8(1), dv.getUint8(2), dv.getUint8(3));
  if (magic !== 'LSMB' || dv.getUint32(4, true) !== 1) throw new Error(`mesh ${which}: bad buffer`);
  const n = dv.getUint32(8, true);
  const f = dv.getUint32(12, true);
  return {
    positions: new Float32Array(buf, 16, 3 * n),
    indices: new Uint32Array(buf, 16 + 12 * n, 3 * f),
  };
}

// Viridis at 9 evenly spaced stops, interpolated linearly.
const VIRIDIS = [
  [0.267, 0.005, 0.329], [0.279, 0.175, 0.483], [0.230, 0.322, 0.546],
  [0.173, 0.449, 0.558], [0.128, 0.567, 0.551], [0.154, 0.678, 0.506],
  [0.363, 0.786, 0.386], [0.667, 0.862, 0.196], [0.993, 0.906, 0.144],
];

function viridis(t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const a = VIRIDIS[i], b = VIRIDIS[i + 1], u = x - i;
  return [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])];
}

function pairColor(i) {
  return new THREE.Color().setHSL((i * 0.618034) % 1, 0.85, 0.5);
}

function bbox(...arrays) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (const a of arrays) {
    for (let i = 0; i < a.length; i += 3) box.expandByPoint(v.set(a[i], a[i + 1], a[i + 2]));
  }
  return box;
}

// ---------------------------------------------------------------- a view

// One canvas: a mesh in a frame that centres and scales it to unit size, an
// orbit camera, and markers. Renders on demand.
class View {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf8f8f8);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.camera.position.set(0, 0, 3.4);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444455, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(1, 1.5, 2);
    this.camera.add(sun);
    this.scene.add(this.camera);
    this.frame = new THREE.Group();
    this.scene.add(this.frame);
    this.markers = new THREE.Group();
    this.frame.add(this.markers);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.mesh = null;
    this.raycaster = new THREE.Raycaster();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() { this.renderer.render(this.scene, this.camera); }

  // Centres the box at the origin and scales its diagonal to 2.
  fit(box) {
    const c = box.getCenter(new THREE.Vector3());
    const d = box.getSize(new THREE.Vector3()).length() || 1;
    const s = 2 / d;
    this.frame.scale.setScalar(s);
    this.frame.position.copy(c).multiplyScalar(-s);
    this.diagonal = d;
    this.frame.updateMatrixWorld(true);
  }

  setMesh(positions, indices, colors) {
    if (this.mesh) {
      this.frame.remove(this.mesh);
      this.mesh.geometry.dispose();
      this.mesh.material.dispose();
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(positions), 3));
    g.setIndex(new THREE.BufferAttribute(indices, 1));
    if (colors) g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    g.computeVertexNormals();
    const m = new THREE.MeshStandardMaterial({
      color: colors ? 0xffffff : 0xc8c4bc, vertexColors: !!colors, roughness: 0.75,
      metalness: 0.0, side: THREE.DoubleSide,
    });
    this.mesh = new THREE.Mesh(g, m);
    this.frame.add(this.mesh);
    this.render();
  }

  // Replaces the positions in place (morph) and refreshes normals.
  updatePositions(positions) {
    const attr = this.mesh.geometry.getAttribute('position');
    attr.array.set(positions);
    attr.needsUpdate = true;
    this.mesh.geometry.computeVertexNormals();
    this.mesh.geometry.computeBoundingSphere();
    this.render();
  }

  setMarkers(points) {  // [{position: Vector3 (mesh coordinates), color, pending}]
    for (const c of [...this.markers.children]) {
      this.markers.remove(c);
      c.geometry.dispose();
      c.material.dispose();
    }
    const r = 0.012 * (this.diagonal || 1);
    for (const p of points) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(p.pending ? 1.4 * r : r, 16, 12),
        new THREE.MeshBasicMaterial({ color: p.color }));
      s.position.copy(p.position);
      this.markers.add(s);
    }
    this.render();
  }

  ndc(clientX, clientY) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    return new THREE.Vector2(((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1);
  }

  // The surface point under a client pixel: face id, barycentric weights in the
  // face's corner order, the point in mesh coordinates; null when off the mesh.
  hit(clientX, clientY) {
    if (!this.mesh) return null;
    this.raycaster.setFromCamera(this.ndc(clientX, clientY), this.camera);
    const hits = this.raycaster.intersectObject(this.mesh, false);
    if (!hits.length) return null;
    const h = hits[0];
    const face = h.faceIndex;
    const idx = this.mesh.geometry.index.array;
    const pos = this.mesh.geometry.getAttribute('position');
    const corners = [idx[3 * face], idx[3 * face + 1], idx[3 * face + 2]];
    const [a, b, c] = corners.map((v) => new THREE.Vector3().fromBufferAttribute(pos, v));
    const local = this.mesh.worldToLocal(h.point.clone());
    const bc = new THREE.Triangle(a, b, c).getBarycoord(local, new THREE.Vector3());
    let w = bc ? [bc.x, bc.y, bc.z].map((x) => Math.max(0, x)) : [1, 0, 0];
    const sum = w[0] + w[1] + w[2];
    w = sum > 0 ? w.map((x) => x / sum) : [1, 0, 0];
    return { face, corners, w, point: local };
  }

  // Client pixel of a point given in mesh coordinates.
  screenOf(local) {
    const p = this.mesh.localToWorld(local.clone()).project(this.camera);
    const rect = this.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
  }
}

// ---------------------------------------------------------------- pairs

function pointPosition(which, p) {
  const pos = state.meshes[which].positions;
  const out = new THREE.Vector3();
  if (p.vertex !== undefined) return out.fromArray(pos, 3 * p.vertex);
  const idx = state.meshes[which].indices;
  for (let c = 0; c < 3; ++c) {
    const v = idx[3 * p.face + c];
    out.x += p.w[c] * pos[3 * v]; out.y += p.w[c] * pos[3 * v + 1]; out.z += p.w[c] * pos[3 * v + 2];
  }
  return out;
}

function describe(p) {
  if (p.vertex !== undefined) return `v ${p.vertex}`;
  return `f ${p.face} (${p.w.map((x) => x.toFixed(2)).join(', ')})`;
}

function refreshPairs() {
  const list = $('#pairs');
  list.replaceChildren();
  state.pairs.forEach((pair, i) => {
    const li = document.createElement('li');
    li.dataset.testid = 'pair';
    li.dataset.index = String(i);
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = `#${pairColor(i).getHexString()}`;
    const text = document.createElement('span');
    text.className = 'text';
    text.textContent = `${pair.name ? pair.name + ': ' : ''}M1 ${describe(pair.src)} ↔ M2 ${describe(pair.dst)}`;
    const del = document.createElement('button');
    del.textContent = '×';
    del.title = 'delete this pair';
    del.className = 'delete';
    del.dataset.testid = 'delete-pair';
    del.addEventListener('click', () => { state.pairs.splice(i, 1); refreshPairs(); });
    li.append(sw, text, del);
    list.append(li);
  });
  list.dataset.count = String(state.pairs.length);
  $('#pair-count').textContent = String(state.pairs.length);
  const pend = [];
  if (state.pending.src) pend.push(`M1 ${describe(state.pending.src)}`);
  if (state.pending.dst) pend.push(`M2 ${describe(state.pending.dst)}`);
  $('#pending').textContent = pend.length ? `pending: ${pend.join(', ')} — now click the other mesh` : '';
  for (const [which, side] of [[1, 'src'], [2, 'dst']]) {
    const marks = state.pairs.map((p, i) => ({ position: pointPosition(which, p[side]), color: pairColor(i) }));
    if (state.pending[side]) {
      marks.push({ position: pointPosition(which, state.pending[side]), color: 0x000000, pending: true });
    }
    views[which].setMarkers(marks);
  }
}

function onPick(which, hit, snap) {
  const side = which === 1 ? 'src' : 'dst';
  let point;
  if (snap) {
    const c = hit.w.indexOf(Math.max(...hit.w));
    point = { vertex: hit.corners[c] };
  } else {
    point = { face: hit.face, w: hit.w };
  }
  state.pending[side] = point;
  if (state.pending.src && state.pending.dst) {
    state.pairs.push({ src: state.pending.src, dst: state.pending.dst });
    state.pending = { src: null, dst: null };
    setStatus(`${state.pairs.length} pair(s)`, 'info');
  }
  refreshPairs();
}

function attachPicking(which) {
  const el = views[which].renderer.domElement;
  let down = null;
  el.addEventListener('pointerdown', (e) => { down = { x: e.clientX, y: e.clientY, button: e.button }; });
  el.addEventListener('pointerup', (e) => {
    if (!down || down.button !== 0) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    down = null;
    if (moved > 4) return;  // a drag rotates the view
    const hit = views[which].hit(e.clientX, e.clientY);
    if (hit) onPick(which, hit, e.shiftKey || $('#snap').checked);
  });
}

// ---------------------------------------------------------------- save / load

function saveRequest() {
  const name = $('#save-path').value.trim();
  const req = { format: $('#format').value, pairs: state.pairs, overwrite: $('#overwrite').checked };
  if (name) req.name = name;
  return req;
}

async function save() {
  setStatus('saving…', 'busy');
  try {
    const r = await api('/api/landmarks/save', saveRequest());
    setStatus(`saved ${r.pairs} pair(s) to ${r.written.join(', ')}`, 'ok');
    $('#status').dataset.written = JSON.stringify(r.written);
  } catch (e) {
    setStatus(e.message, 'error');
  }
}

async function download(ev) {
  ev.preventDefault();
  try {
    const r = await api('/api/landmarks/export', saveRequest());
    for (const f of r.files) {
      const a = document.createElement('a');
      a.href = URL.createObjectURL(new Blob([f.text], { type: 'text/plain' }));
      a.download = f.name;
      a.click();
      URL.revokeObjectURL(a.href);
    }
    setStatus(`exported ${r.files.map((f) => f.name).join(', ')}`, 'ok');
  } catch (e) {
    setStatus(e.message, 'error');
  }
}

async function load(files) {
  try {
    const list = [...files];
    const texts = await Promise.all(list.map((f) => f.text()));
    const ext = (f) => f.name.toLowerCase().split('.').pop();
    let req;
    if (list.length === 2 && list.every((f) => ext(f) === 'pp')) {
      req = { format: 'pp', m1: texts[0], m2: texts[1], name: `${list[0].name} + ${list[1].name}` };
    } else if (list.length === 1) {
      req = { format: ext(list[0]) === 'json' ? 'json' : 'csv', text: texts[0], name: list[0].name };
    } else {
      throw new Error('load: choose one CSV/JSON file, or two .pp files (M1\'s, then M2\'s)');
    }
    const r = await api('/api/landmarks/parse', req);
    state.pairs = r.pairs;
    state.pending = { src: null, dst: null };
    refreshPairs();
    setStatus(`loaded ${r.pairs.length} pair(s)${r.notes.length ? '\n' + r.notes.join('\n') : ''}`, 'ok');
  } catch (e) {
    setStatus(e.message, 'error');
  }
}

// ---------------------------------------------------------------- bake

function morphed(a, b, t) {
  const out = new Float32Array(a.length);
  for (let i = 0; i < a.length; ++i) out[i] = (1 - t) * a[i] + t * b[i];
  return out;
}

function errorColors(err, max) {
  const c = new Float32Array(3 * err.length);
  for (let i = 0; i < err.length; ++i) c.set(viridis(max > 0 ? err[i] / max : 0), 3 * i);
  return c;
}

function showMorph() {
  const t = Number($('#morph').value);
  $('#morph-value').textContent = t.toFixed(2);
  if (!state.bake) return;
  views.r1.updatePositions(morphed(state.meshes[1].positions, state.bake.m1p, t));
  views.r2.updatePositions(morphed(state.meshes[2].positions, state.bake.m2p, t));
}

async function bake() {
  const button = $('#bake');
  button.disabled = true;
  setStatus('baking…', 'busy');
  try {
    const r = await api('/api/bake', { pairs: state.pairs });
    const m1p = decodeFloat32(r.m1_as_m2.positions), m2p = decodeFloat32(r.m2_as_m1.positions);
    const e1 = decodeFloat32(r.m1_as_m2.error), e2 = decodeFloat32(r.m2_as_m1.error);
    const max = Math.max(r.m1_as_m2.error_max, r.m2_as_m1.error_max);
    const refit = !state.bake || r.rebuilt;
    state.bake = { answer: r, m1p, m2p };
    const t = Number($('#morph').value);
    for (const [key, which, mapped, err] of [['r1', 1, m1p, e1], ['r2', 2, m2p, e2]]) {
      const v = views[key];
      if (refit) v.fit(bbox(state.meshes[which].positions, mapped));  // kept while iterating
      v.setMesh(morphed(state.meshes[which].positions, mapped, t), state.meshes[which].indices,
        errorColors(err, max));
    }
    const rv = $('#result-view');
    Object.assign(rv.dataset, {
      state: 'baked',
      iterations: String(r.iterations),
      vertices: String(r.m1_as_m2.vertices),
      constraints: String(r.constraints.total),
      errorMean: String(r.m1_as_m2.error_mean),
      errorMax: String(r.m1_as_m2.error_max),
    });
    const fmt = (x) => x.toExponential(2);
    $('#result-stats').textContent =
      `iteration ${r.iterations}${r.rebuilt ? ' (new landmarks: mapper rebuilt)' : ''}, ` +
      `${r.constraints.total} constraints (${r.landmarks} landmarks). ` +
      `M1′→M2 error mean ${fmt(r.m1_as_m2.error_mean)} max ${fmt(r.m1_as_m2.error_max)}; ` +
      `M2′→M1 mean ${fmt(r.m2_as_m1.error_mean)} max ${fmt(r.m2_as_m1.error_max)} ` +
      `(fractions of the target's bbox diagonal)`;
    $('#colorbar-max').textContent = fmt(max);
    setStatus(`baked in ${r.seconds.toFixed(2)} s${r.notes.length ? '\n' + r.notes.join('\n') : ''}`, 'ok');
  } catch (e) {
    setStatus(e.message, 'error');
  } finally {
    button.disabled = false;
  }
}

// ---------------------------------------------------------------- start

const views = {};

// Test hooks (tests/pick): where a vertex is on screen, and whether it is the
// visible surface there.
window.lsmapPick = {
  ready: false,
  state,
  screenPointOfVertex(view, v) {
    const which = Number(String(view).replace('view', ''));
    const vw = views[which];
    const local = new THREE.Vector3().fromArray(state.meshes[which].positions, 3 * v);
    const p = vw.screenOf(local);
    const hit = vw.hit(p.x, p.y);
    const visible = !!hit && (hit.corners.includes(v) || hit.point.distanceTo(local) < 1e-3 * vw.diagonal);
    return { x: p.x, y: p.y, visible };
  },
};

async function start() {
  try {
    const infoRes = await fetch('/api/info', { headers: { 'X-Lsmap-Token': TOKEN } });
    if (!infoRes.ok) throw new Error((await infoRes.json().catch(() => ({}))).error || `HTTP ${infoRes.status}`);
    state.info = await infoRes.json();
    $('#m1-name').textContent = state.info.m1.path;
    $('#m2-name').textContent = state.info.m2.path;
    $('#meshinfo').textContent =
      `M1 ${state.info.m1.vertices} v / ${state.info.m1.faces} f · M2 ${state.info.m2.vertices} v / ` +
      `${state.info.m2.faces} f · ${state.info.options.mode} mode, ${state.info.options.laplacian}`;
    [state.meshes[1], state.meshes[2]] = await Promise.all([fetchMesh(1), fetchMesh(2)]);
    views[1] = new View($('#view1'));
    views[2] = new View($('#view2'));
    views.r1 = new View($('#result1'));
    views.r2 = new View($('#result2'));
    for (const which of [1, 2]) {
      views[which].fit(bbox(state.meshes[which].positions));
      views[which].setMesh(state.meshes[which].positions, state.meshes[which].indices);
      attachPicking(which);
    }
    state.pairs = state.info.pairs || [];
    refreshPairs();
    $('#save').addEventListener('click', save);
    $('#download').addEventListener('click', download);
    $('#load-file').addEventListener('change', (e) => load(e.target.files));
    $('#bake').addEventListener('click', bake);
    $('#morph').addEventListener('input', showMorph);
    $('#clear').addEventListener('click', () => {
      state.pairs = [];
      state.pending = { src: null, dst: null };
      refreshPairs();
    });
    setStatus(`ready: ${state.pairs.length} pair(s) loaded`, 'ready');
    window.lsmapPick.ready = true;
  } catch (e) {
    setStatus(`could not start: ${e.message}`, 'error');
  }
}

start();
