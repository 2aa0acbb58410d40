#!/usr/bin/env node
// threejs_bvh.mjs: a BVH file as three.js's own BVHLoader reads it, played at each of its keys: every
// joint's world position per frame, for tests/cli/import_reference_test.cpp (anim-import against it).
//
//   node threejs_bvh.mjs FILE.bvh
//
// stdout: {"times": [t0, t1, ...], "nodes": {"<joint>": [[x, y, z] at times[0], ...], ...}}
//
// The file is parsed by BVHLoader.parse (three 0.187.0, pinned in package.json; it reads the first
// ROOT only). Each of the clip's tracks (`<bone>.position`, `<bone>.quaternion`) is evaluated with
// three's own interpolant (track.createInterpolant(): linear for positions, slerpFlat for
// quaternions) at the clip's key times (the tracks' Float32Array times), written to its bone, and
// every bone's world position is read with Object3D.getWorldPosition after root.updateMatrixWorld(true).
// BVHLoader names every End Site bone "ENDSITE"; here each is named after its joint as anim-import
// names it: "<joint>_end", then "<joint>_end2", ... for further End Sites of one joint.
// Errors: one line `threejs_bvh: error: WHERE: message`; exit 1 bad input, 2 usage, 3 I/O, 5 internal.
import fs from 'node:fs';
import process from 'node:process';
import * as THREE from 'three';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';

const PROG = 'threejs_bvh';

function fail(code, where, message) {
  process.stderr.write(`${PROG}: error: ${where}: ${message}\n`);
  return code;
}

function main(argv) {
  if (argv.length !== 1 || argv[0].startsWith('-')) return fail(2, 'usage', 'node threejs_bvh.mjs FILE.bvh');
  let text;
  try {
    text = fs.readFileSync(argv[0], 'utf8');
  } catch (e) {
    return fail(3, argv[0], e.message);
  }
  let result;
  try {
    result = new BVHLoader().parse(text);
  } catch (e) {
    return fail(1, argv[0], `BVHLoader: ${e.message}`);
  }
  const bones = result.skeleton.bones;
  const byName = new Map();
  for (const bone of bones) {
    if (bone.name === 'ENDSITE') {
      const base = `${bone.parent.name}_end`;
      let name = base;
      for (let k = 2; byName.has(name); ++k) name = `${base}${k}`;
      bone.name = name;
    }
    byName.set(bone.name, bone);
  }
  const tracks = result.clip.tracks.map((track) => {
    const dot = track.name.lastIndexOf('.');
    return { bone: byName.get(track.name.slice(0, dot)), property: track.name.slice(dot + 1),
      interpolant: track.createInterpolant() };
  });
  const times = Array.from(result.clip.tracks[0].times);
  const nodes = {};
  for (const bone of bones) nodes[bone.name] = [];
  const root = bones[0];
  const p = new THREE.Vector3();
  for (const t of times) {
    for (const { bone, property, interpolant } of tracks) {
      const v = interpolant.evaluate(t);
      if (property === 'position') bone.position.fromArray(v);
      else bone.quaternion.fromArray(v);
    }
    root.updateMatrixWorld(true);
    for (const bone of bones) nodes[bone.name].push(bone.getWorldPosition(p).toArray());
  }
  process.stdout.write(`${JSON.stringify({ times, nodes })}\n`);
  return 0;
}

process.exitCode = (() => {
  try {
    return main(process.argv.slice(2));
  } catch (e) {
    return fail(5, 'internal', e && e.stack ? e.stack : String(e));
  }
})();
