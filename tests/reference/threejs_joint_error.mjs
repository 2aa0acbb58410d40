#!/usr/bin/env node
// threejs_joint_error.mjs: how far OTHER's animations move the nodes from ORIGINAL's, as three.js plays
// them: the independent check of anim-compress's error bound (tests/cli/compress_reference_test.cpp).
//
//   node threejs_joint_error.mjs [--hz 240] ORIGINAL.gltf|.glb OTHER.gltf|.glb
//
// stdout: {"model_size", "hz", "nodes_compared", "bytes_original", "bytes_other",
//          "animations": [{"index", "other_index", "name", "duration_s", "samples", "bytes_original",
//                          "bytes_other", "max_error", "max_error_relative", "worst_node", "worst_time_s"}],
//          "max_error", "max_error_relative"}
//
// Both files are played by threejs_mix.mjs (beside this file, self-checked against an independent FK),
// one animation at a time as a weight-1 LoopRepeat action of THREE.AnimationMixer, so this script
// holds no glTF sampling of its own. Each of ORIGINAL's animations is matched in OTHER by name (the
// only one with that name), else by index. Nodes are matched by threejs_mix's output key (the node's
// name, "node<index>" for an unnamed one, "#<index>" appended to a repeated name). Samples: t = k / hz
// for every t below the clip's three.js duration (its largest last key time); at the duration itself
// a LoopRepeat action shows frame 0 again, so the end instant is approached within 1 / hz.
// max_error: the largest distance between a node's world position (Object3D.getWorldPosition) in the
// two files at any sample. model_size: the diagonal of the box around every node's rest world position
// in ORIGINAL. Animation bytes: count x element size of the distinct accessors used as a sampler input
// or output (one accessor shared by samplers counted once), read from the files' JSON.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';
import { fileURLToPath } from 'node:url';

const PROG = 'threejs_joint_error';
const MIX = path.join(path.dirname(fileURLToPath(import.meta.url)), 'threejs_mix.mjs');
const USAGE = `usage: node threejs_joint_error.mjs [--hz 240] ORIGINAL OTHER
World-space node error of OTHER's animations against ORIGINAL's, played by three.js's AnimationMixer
(through threejs_mix.mjs), sampled at --hz (default 240); JSON on stdout.
Exit codes: 0 ok, 1 bad input data, 2 usage, 3 I/O, 5 internal error.`;

class CliError extends Error {
  constructor(code, where, message) {
    super(message);
    this.code = code;
    this.where = where;
  }
}

// The glTF JSON of a file (GLB: its JSON chunk), for animation names and accessor sizes only.
function readJson(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    throw new CliError(3, file, e.message);
  }
  let text = bytes;
  if (bytes.length >= 20 && bytes.readUInt32LE(0) === 0x46546c67) {
    const length = bytes.readUInt32LE(12);
    if (bytes.readUInt32LE(16) !== 0x4e4f534a || 20 + length > bytes.length) {
      throw new CliError(1, file, 'GLB without a JSON chunk first');
    }
    text = bytes.subarray(20, 20 + length);
  }
  try {
    return JSON.parse(Buffer.from(text).toString('utf8').replace(/^\uFEFF/, ''));
  } catch (e) {
    throw new CliError(1, file, `not glTF (GLB or JSON): ${e.message}`);
  }
}

const COMPONENT_BYTES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

function animationBytes(json, only) {
  const used = new Set();
  (json.animations || []).forEach((a, i) => {
    if (only !== undefined && i !== only) return;
    for (const s of a.samplers || []) {
      used.add(s.input);
      used.add(s.output);
    }
  });
  let total = 0;
  for (const index of used) {
    const a = (json.accessors || [])[index];
    if (a) total += a.count * (TYPE_COMPONENTS[a.type] || 0) * (COMPONENT_BYTES[a.componentType] || 0);
  }
  return total;
}

function matchAnimation(original, other, index) {
  const name = (original.animations[index] || {}).name;
  const anims = other.animations || [];
  if (typeof name === 'string' && name !== '') {
    const found = anims.map((a, i) => (a.name === name ? i : -1)).filter((i) => i >= 0);
    if (found.length === 1) return found[0];
  }
  return index < anims.length ? index : -1;
}

// Runs threejs_mix.mjs on `file` with `spec`; its {"times", "nodes"}.
function play(file, spec, dir) {
  const specFile = path.join(dir, 'spec.json');
  fs.writeFileSync(specFile, JSON.stringify(spec));
  const r = spawnSync(process.execPath, [MIX, file, specFile], { encoding: 'utf8', maxBuffer: 1 << 30 });
  if (r.status !== 0) {
    const line = (r.stderr || '').trim().split('\n').pop() || `exit ${r.status}`;
    throw new CliError(r.status === null ? 5 : r.status, file, `threejs_mix: ${line}`);
  }
  return JSON.parse(r.stdout);
}

// The clip's duration as three.js computes it (AnimationClip.resetDuration: the largest last key time,
// stored as float32).
function clipDuration(json, animIndex) {
  let end = 0;
  for (const s of json.animations[animIndex].samplers || []) {
    const input = (json.accessors || [])[s.input];
    if (input && Array.isArray(input.max)) end = Math.max(end, Math.fround(input.max[0]));
  }
  return end;
}

function measure(originalFile, otherFile, hz) {
  const original = readJson(originalFile);
  const other = readJson(otherFile);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'threejs-joint-error-'));
  try {
    const rest = play(originalFile, { duration: 0, fps: 1, layers: [] }, dir).nodes;
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const key of Object.keys(rest)) {
      for (let c = 0; c < 3; ++c) {
        lo[c] = Math.min(lo[c], rest[key][0][c]);
        hi[c] = Math.max(hi[c], rest[key][0][c]);
      }
    }
    const size = Object.keys(rest).length ? Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) : 0;
    const relative = size > 0 ? 1 / size : 0;
    const animations = [];
    let maxError = 0;
    let compared = 0;
    (original.animations || []).forEach((anim, i) => {
      const j = matchAnimation(original, other, i);
      if (j < 0) throw new CliError(1, otherFile, `no animation for ORIGINAL's animation ${i} (${JSON.stringify(anim.name || '')})`);
      const duration = clipDuration(original, i);
      // Every k / hz strictly below the duration (see the file comment); at least t = 0.
      let last = Math.max(0, Math.ceil(duration * hz) - 1);
      while (last > 0 && last / hz >= duration) --last;
      const spec = (index) => ({ duration: last / hz, fps: hz, layers: [{ animation: index, mode: 'cycle' }] });
      const a = play(originalFile, spec(i), dir);
      const b = play(otherFile, spec(j), dir);
      const entry = { index: i, other_index: j, name: anim.name || '', duration_s: duration, samples: a.times.length,
        bytes_original: animationBytes(original, i), bytes_other: animationBytes(other, j),
        max_error: 0, max_error_relative: 0, worst_node: '', worst_time_s: 0 };
      const keys = Object.keys(a.nodes).filter((key) => key in b.nodes);
      compared = Math.max(compared, keys.length);
      for (const key of keys) {
        a.nodes[key].forEach((p, k) => {
          const q = b.nodes[key][k];
          const d = Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
          if (d > entry.max_error) Object.assign(entry, { max_error: d, worst_node: key, worst_time_s: a.times[k] });
        });
      }
      entry.max_error_relative = entry.max_error * relative;
      maxError = Math.max(maxError, entry.max_error);
      animations.push(entry);
    });
    return { model_size: size, hz, nodes_compared: compared, bytes_original: animationBytes(original),
      bytes_other: animationBytes(other), animations, max_error: maxError, max_error_relative: maxError * relative };
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

function main(argv) {
  let hz = 240;
  const positional = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    if (a === '--help' || a === '-h') {
      process.stdout.write(`${USAGE}\n`);
      return 0;
    }
    if (a === '--hz') {
      hz = Number(argv[++i]);
      if (!Number.isFinite(hz) || hz < 1 || hz > 1e5) throw new CliError(2, '--hz', 'must be a number from 1 to 100000');
    } else if (a.startsWith('-')) {
      throw new CliError(2, a, 'unknown option (see --help)');
    } else {
      positional.push(a);
    }
  }
  if (positional.length !== 2) throw new CliError(2, 'usage', 'expected ORIGINAL and OTHER (see --help)');
  process.stdout.write(`${JSON.stringify(measure(positional[0], positional[1], hz))}\n`);
  return 0;
}

// One error line on stderr; its exit code (5 for anything that is not a CliError: a bug).
function failure(e) {
  const known = e instanceof CliError;
  const text = known ? `${e.where}: ${String(e.message).replace(/\s*\n\s*/g, ' ')}` : `internal: ${e && e.stack ? e.stack : e}`;
  process.stderr.write(`${PROG}: error: ${text}\n`);
  return known ? e.code : 5;
}

process.exitCode = (() => {
  try {
    return main(process.argv.slice(2));
  } catch (e) {
    return failure(e);
  }
})();
