// Checks .glb files two ways: the Khronos glTF-Validator (no errors), and
// three.js's GLTFLoader (they load, with their morph targets and animation).
// Prints one JSON line per file; exits 1 if any file fails.
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const load = (bytes) => new Promise((resolve, reject) => {
  const buf = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  new GLTFLoader().parse(buf, '', resolve, reject);
});

let failed = false;
for (const path of process.argv.slice(2)) {
  const bytes = readFileSync(path);
  const report = await validator.validateBytes(new Uint8Array(bytes), { uri: path, maxIssues: 100 });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  let three;
  try {
    const gltf = await load(bytes);
    let mesh = null;
    gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
    three = {
      vertices: mesh.geometry.attributes.position.count,
      morphTargets: (mesh.geometry.morphAttributes.position || []).length,
      influences: mesh.morphTargetInfluences ? mesh.morphTargetInfluences.length : 0,
      animations: gltf.animations.map((a) => ({ name: a.name, tracks: a.tracks.length, duration: a.duration })),
    };
  } catch (e) {
    three = { error: String(e) };
    failed = true;
  }
  console.log(JSON.stringify({ path, numErrors, numWarnings, numInfos, numHints,
    errors: messages.filter((m) => m.severity === 0), three }));
  if (numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
