// Loads a .glb written by `lsmap morph --format gltf` with three.js' GLTFLoader
// (the loader three.js applications use) and prints what a player sees as JSON:
// per mesh its name, vertex and index counts, morph target names, positions
// (base + weight 1 delta, as three.js applies them) and the animation tracks.
// Usage: node read_glb.mjs WEB_NODE_MODULES FILE.glb
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';

const [modules, file] = process.argv.slice(2);
const { GLTFLoader } = await import(
  pathToFileURL(`${modules}/three/examples/jsm/loaders/GLTFLoader.js`).href);
const bytes = readFileSync(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) =>
  new GLTFLoader().parse(buffer, '', resolve, reject));
const meshes = [];
gltf.scene.traverse((o) => {
  if (!o.isMesh) return;
  const g = o.geometry;
  const base = g.attributes.position.array;
  const delta = g.morphAttributes.position[0].array;
  meshes.push({
    name: o.name,
    vertices: g.attributes.position.count,
    indices: g.index.count,
    relative: g.morphTargetsRelative,
    targets: Object.keys(o.morphTargetDictionary),
    influences: Array.from(o.morphTargetInfluences),
    translation: o.position.toArray(),
    base: Array.from(base),
    end: Array.from(base, (v, i) => v + delta[i]),
  });
});
const tracks = gltf.animations.flatMap((a) =>
  a.tracks.map((t) => ({ clip: a.name, name: t.name, times: Array.from(t.times),
                         values: Array.from(t.values) })));
console.log(JSON.stringify({ meshes, tracks }));
