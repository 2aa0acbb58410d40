#!/usr/bin/env node
// threejs_preview.mjs: reference for anim-preview's joints. three.js plays one animation of a file
// (through threejs_mix.mjs, beside this file: its AnimationMixer and Object3D world matrices, no
// sampling or FK of anim-tools) and this script projects every node's world position with the
// camera anim-preview reports (PreviewReport::framing.camera), the way libanim/render/camera.h does.
//
//   node threejs_preview.mjs FILE.gltf|FILE.glb ANIM_INDEX FPS DURATION_S CAMERA.json
//
// CAMERA.json: {"right": [x,y,z], "up": [x,y,z], "back": [x,y,z], "center_uv": [u,v],
//               "pixels_per_unit": s, "width": w, "height": h}
// stdout: {"times": [0, 1/FPS, ... DURATION_S], "pixels": {"<node key>": [[x, y, depth] per time]}}
//   x = w/2 + (p.right - u) * s, y = h/2 - (p.up - v) * s, depth = p.back (cell pixels, y down).
// Node keys are threejs_mix's: the node's name, "node<index>" for an unnamed one, "#<index>"
// appended to a repeated name. Exit codes: 0 ok, 2 usage, or threejs_mix's code.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';
import { fileURLToPath } from 'node:url';

const PROG = 'threejs_preview';
const MIX = path.join(path.dirname(fileURLToPath(import.meta.url)), 'threejs_mix.mjs');

function fail(code, message) {
  process.stderr.write(`${PROG}: error: ${message}\n`);
  process.exit(code);
}

const args = process.argv.slice(2);
if (args.length !== 5) fail(2, 'usage: node threejs_preview.mjs FILE ANIM_INDEX FPS DURATION_S CAMERA.json');
const [file, animText, fpsText, durationText, cameraFile] = args;
const anim = Number(animText), fps = Number(fpsText), duration = Number(durationText);
if (!Number.isInteger(anim) || anim < 0) fail(2, `ANIM_INDEX must be an index, not '${animText}'`);
if (!(fps > 0) || !(duration >= 0)) fail(2, 'FPS must be positive and DURATION_S not negative');
let camera;
try {
  camera = JSON.parse(fs.readFileSync(cameraFile, 'utf8'));
} catch (e) {
  fail(3, `${cameraFile}: ${e.message}`);
}

const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'threejs-preview-'));
let played;
try {
  const specFile = path.join(dir, 'spec.json');
  fs.writeFileSync(specFile, JSON.stringify({ duration, fps, layers: [{ animation: anim, mode: 'cycle' }] }));
  const r = spawnSync(process.execPath, [MIX, file, specFile], { encoding: 'utf8', maxBuffer: 1 << 30 });
  if (r.status !== 0) fail(r.status === null ? 5 : r.status, `threejs_mix: ${(r.stderr || '').trim()}`);
  played = JSON.parse(r.stdout);
} finally {
  fs.rmSync(dir, { recursive: true, force: true });
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const project = (p) => [
  camera.width / 2 + (dot(p, camera.right) - camera.center_uv[0]) * camera.pixels_per_unit,
  camera.height / 2 - (dot(p, camera.up) - camera.center_uv[1]) * camera.pixels_per_unit,
  dot(p, camera.back),
];
const pixels = {};
for (const [key, positions] of Object.entries(played.nodes)) pixels[key] = positions.map(project);
process.stdout.write(JSON.stringify({ times: played.times, pixels }) + '\n');
