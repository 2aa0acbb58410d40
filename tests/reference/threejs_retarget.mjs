#!/usr/bin/env node
// threejs_retarget.mjs: the reference for anim-retarget --align-rest none: three.js's own
// SkeletonUtils.retargetClip, given the bone map, the per-bone offsets G_source,rest^-1 * G_target,rest
// and the hips scale (tests/cli/retarget_reference_test.cpp compares anim-retarget's keys with these).
//
//   node threejs_retarget.mjs TARGET.gltf|.glb SOURCE.gltf|.glb REPORT.json ANIM
//
// REPORT.json is anim-retarget's --report: its first source's map (target joint -> source joint) and
// hips scale; ANIM is the source animation's name. The files are read with threejs_mix.mjs's loader
// (one Object3D per node); the first skin's joints become the bones of a THREE.Skeleton (isBone set,
// boneInverses from the file), hung on each scene's root, which is what retargetClip takes as target
// and source. Rests are the bind poses anchored as anim-retarget anchors them: world = C * IBM_j^-1 with
// C = W(root joint) * IBM(root joint), W the node pose. Both sample rigs face +Z, so no frame rotation
// is applied. The hips' position: retargetClip sets scale * (p_source + hipPosition); hipPosition =
// p_target,rest / scale - p_source,rest gives anim-retarget's p_target,rest + scale * (p_source - p_source,rest).
//
// stdout: {"times": [...], "rotations": {"<target joint>": [[x, y, z, w] at each time]},
//          "hips": "<target joint>", "hips_positions": [[x, y, z] at each time]}  (local, as the tracks)
import fs from 'node:fs';
import process from 'node:process';
import * as THREE from 'three';
import * as SkeletonUtils from 'three/addons/utils/SkeletonUtils.js';
import { CliError, loadDocument, readAccessor, buildScene, readAnimation, buildClip } from './threejs_mix.mjs';

// The document's scene with its first skin as a THREE.Skeleton on the root, and the joints' rest world matrices.
function rig(doc) {
  const scene = buildScene(doc);
  const skin = (doc.json.skins || [])[0];
  if (!skin) throw new CliError(1, doc.file, 'no skin');
  const joints = skin.joints;
  const ibm = readAccessor(doc, skin.inverseBindMatrices).data;
  const inverses = joints.map((_, i) => new THREE.Matrix4().fromArray(Array.from(ibm.slice(16 * i, 16 * i + 16))));
  const bones = joints.map((j) => {
    const o = scene.objects[j];
    o.isBone = true;
    return o;
  });
  scene.root.updateMatrixWorld(true);
  const isJoint = new Set(joints);
  let root = 0;
  for (let i = 0; i < joints.length; ++i) {
    let p = scene.parent[joints[i]];
    while (p !== -1 && !isJoint.has(p)) p = scene.parent[p];
    if (p === -1) { root = i; break; }
  }
  const anchor = scene.objects[joints[root]].matrixWorld.clone().multiply(inverses[root]);
  const rest = new Map();
  joints.forEach((j, i) => rest.set(scene.objects[j].name, anchor.clone().multiply(inverses[i].clone().invert())));
  scene.root.skeleton = new THREE.Skeleton(bones, inverses);
  return { scene, rest };
}

function rotationOf(m) {
  const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
  m.decompose(p, q, s);
  return q;
}

function main(argv) {
  if (argv.length !== 4) throw new CliError(2, 'usage', 'expected TARGET SOURCE REPORT.json ANIM');
  const [targetFile, sourceFile, reportFile, animName] = argv;
  const target = rig(loadDocument(targetFile));
  const sourceDoc = loadDocument(sourceFile);
  const source = rig(sourceDoc);
  const report = JSON.parse(fs.readFileSync(reportFile, 'utf8')).sources[0];
  const index = (sourceDoc.json.animations || []).findIndex((a) => a.name === animName);
  if (index < 0) throw new CliError(2, sourceFile, `no animation ${animName}`);
  const clip = buildClip(source.scene, readAnimation(sourceDoc, index));
  const names = {};
  const localOffsets = {};
  let hips = null;
  for (const pair of report.map) {
    names[pair.target] = pair.source;
    const offset = rotationOf(source.rest.get(pair.source)).invert().multiply(rotationOf(target.rest.get(pair.target)));
    localOffsets[pair.target] = new THREE.Matrix4().makeRotationFromQuaternion(offset);
    if (pair.bone === 'hips') hips = pair;
  }
  const scale = report.hips_scale;
  const pt = new THREE.Vector3().setFromMatrixPosition(target.rest.get(hips.target));
  const ps = new THREE.Vector3().setFromMatrixPosition(source.rest.get(hips.source));
  const hipPosition = pt.clone().divideScalar(scale).sub(ps);
  const out = SkeletonUtils.retargetClip(target.scene.root, source.scene.root, clip,
    { names, localOffsets, hip: hips.source, scale, hipPosition });
  const result = { times: [], rotations: {}, hips: hips.target, hips_positions: [] };
  for (const track of out.tracks) {
    const bone = track.name.slice(track.name.indexOf('[') + 1, track.name.lastIndexOf(']'));
    const width = track.name.endsWith('.quaternion') ? 4 : 3;
    const rows = [];
    for (let k = 0; k < track.times.length; ++k) rows.push(Array.from(track.values.slice(k * width, k * width + width)));
    if (result.times.length === 0) result.times = Array.from(track.times);
    if (width === 4) result.rotations[bone] = rows;
    else if (bone === hips.target) result.hips_positions = rows;
  }
  process.stdout.write(`${JSON.stringify(result)}\n`);
  return 0;
}

try {
  process.exitCode = main(process.argv.slice(2));
} catch (e) {
  process.stderr.write(`threejs_retarget: error: ${e.where || 'internal'}: ${e && e.stack ? e.stack : e}\n`);
  process.exitCode = e instanceof CliError ? e.code : 5;
}
