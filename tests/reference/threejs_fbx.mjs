#!/usr/bin/env node
// threejs_fbx.mjs: an FBX file as three.js's own FBXLoader reads it, played by three's AnimationMixer at
// the given times: every bone's world position, for tests/fbx/fbx_import_test.cpp (anim-import of the
// same file against it).
//
//   node threejs_fbx.mjs FILE.fbx T0 T1 ...
//
// stdout: {"times": [T0, T1, ...], "nodes": {"<bone>": [[x, y, z] at times[0], ...], ...}}
//
// The file is parsed by FBXLoader.parse (three 0.187.0, pinned in package.json); the first animation
// clip plays through an AnimationMixer (mixer.setTime(t)), then the scene's updateMatrixWorld(true)
// and each Bone's getWorldPosition. FBXLoader applies no unit scale and no axis conversion (it reads
// the numbers as they are), so the caller gives it a Y-up file whose units are metres. Textures are
// not loaded: node has no image decoder (a stub document gives FBXLoader's ImageLoader an inert image).
// Errors: one line `threejs_fbx: error: WHERE: message`; exit 1 bad input, 2 usage, 3 I/O, 5 internal.
import fs from 'node:fs';
import process from 'node:process';
import * as THREE from 'three';
import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';

const PROG = 'threejs_fbx';

function fail(code, where, message) {
  process.stderr.write(`${PROG}: error: ${where}: ${message}\n`);
  return code;
}

// An <img> that never loads: FBXLoader asks for one per texture.
globalThis.document = {
  createElementNS: () => ({ addEventListener() {}, removeEventListener() {}, set src(v) {}, style: {} }),
};

function main(argv) {
  if (argv.length < 2 || argv[0].startsWith('-'))
    return fail(2, 'usage', 'node threejs_fbx.mjs FILE.fbx T0 T1 ...');
  const times = argv.slice(1).map(Number);
  if (times.some((t) => !Number.isFinite(t))) return fail(2, 'usage', 'times must be numbers');
  let bytes;
  try {
    bytes = fs.readFileSync(argv[0]);
  } catch (e) {
    return fail(3, argv[0], e.message);
  }
  let group;
  try {
    const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    group = new FBXLoader().parse(buffer, '');
  } catch (e) {
    return fail(1, argv[0], `FBXLoader: ${e.message}`);
  }
  if (!group.animations.length) return fail(1, argv[0], 'FBXLoader found no animation');
  const bones = [];
  group.traverse((o) => {
    if (o.isBone) bones.push(o);
  });
  const mixer = new THREE.AnimationMixer(group);
  mixer.clipAction(group.animations[0]).play();
  const nodes = {};
  for (const bone of bones) nodes[bone.name] = [];
  const p = new THREE.Vector3();
  for (const t of times) {
    mixer.setTime(t);
    group.updateMatrixWorld(true);
    for (const bone of bones) nodes[bone.name].push(bone.getWorldPosition(p).toArray());
  }
  process.stdout.write(`${JSON.stringify({ times, clip: group.animations[0].name, nodes })}\n`);
  return 0;
}

process.exitCode = (() => {
  try {
    return main(process.argv.slice(2));
  } catch (e) {
    return fail(5, 'internal', e && e.stack ? e.stack : String(e));
  }
})();
