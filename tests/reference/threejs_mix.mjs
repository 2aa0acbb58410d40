#!/usr/bin/env node
// threejs_mix.mjs: reference player for anim-mix. Plays the layers of a SPEC.json on a glTF file with
// three.js's own AnimationMixer and prints every node's world position at each sample time.
//
//   node threejs_mix.mjs [--stream] [--literal-start-at] [-v] FILE.gltf|FILE.glb SPEC.json|-
//   node threejs_mix.mjs --self-check [FILE.gltf|FILE.glb ...]
//
// stdout: {"times": [t0, t1, ...], "nodes": {"<node name>": [[x, y, z] at t0, [x, y, z] at t1, ...], ...}}
//
// The file is read here, not with GLTFLoader (which needs browser image APIs): GLB or glTF JSON (told
// by the bytes), buffers from the BIN chunk, data URIs or files beside the .gltf; accessors with
// byteStride, sparse substitution and normalized integers (glTF 2.0 3.11: signed max(c/(2^(b-1)-1), -1),
// unsigned c/(2^b-1)). One THREE.Object3D per glTF node (unnamed ones are named "node<index>"), one
// THREE.AnimationClip per glTF animation with a VectorKeyframeTrack (.position/.scale) or a
// QuaternionKeyframeTrack (.quaternion) per channel; LINEAR -> InterpolateLinear (slerp for rotations),
// STEP -> InterpolateDiscrete, CUBICSPLINE -> the glTF Hermite spline (Appendix C), written here the way
// three's GLTFLoader installs its GLTFCubicSplineInterpolant (custom createInterpolant, normalized
// result for rotations). Clip duration is three's: AnimationClip.resetDuration = the largest last key
// time, and a clip always starts at time 0 (before its first key a track holds its first value).
//
// HOW THREE.JS COMBINES SEVERAL ACTIONS ON ONE PROPERTY (three r187; see README.md for the details)
//   * Every animated property has one PropertyMixer (src/animation/PropertyMixer.js) shared by all
//     actions whose tracks have the same track name. Each AnimationMixer.update() runs the active
//     actions in the order they were play()ed; AnimationAction._update evaluates each track and calls
//     PropertyMixer.accumulate(accuIndex, w) only when its effective weight w > 0:
//       first contribution:  acc = v,  W = w
//       each further one:    W += w;  acc = mix(acc, v, w / W)   (mix = lerp, or slerp for quaternions)
//     so positions/scales get the weighted mean sum(w*v)/sum(w); rotations a running slerp (order-
//     dependent for 3+ contributions). Weights are NOT normalized to 1: weights 1 and 4 give 0.2/0.8.
//   * PropertyMixer.apply(): if the total W < 1 the result is blended toward the ORIGINAL value
//     (captured by saveOriginalState when the first action using the property was play()ed, i.e. the
//     node's rest TRS here): acc = mix(acc, original, 1 - W). W = 0 (nobody contributes) gives the
//     rest value. W >= 1: no rest blending at all.
//   * Fades (AnimationAction._scheduleFading): a LinearInterpolant over MIXER time with times
//     [now, now + d] and values [0, 1] (fadeIn) or [1, 0] (fadeOut), held flat outside; the effective
//     weight is weight * ramp (AnimationAction._updateWeight). Its times, values and result are
//     Float32Arrays (AnimationMixer._lendControlInterpolant). An action has ONE weight interpolant:
//     fadeOut replaces a running fadeIn and restarts from 1. Once faded out to 0 the action is disabled.
//   * LoopOnce (AnimationAction._updateTime): when the action's time reaches >= clip duration it is
//     clamped and, with clampWhenFinished = false, the action is disabled in the same update, so at
//     its exact end time (and after) it contributes nothing. LoopRepeat wraps with
//     time -= duration * floor(time / duration).
//   * Time: action time advances by mixer delta * timeScale. startAt(T): before T the action does not
//     advance but IS STILL EVALUATED at its time 0 with its full weight (only a pending fadeIn hides
//     it); the update that crosses T advances it by exactly (mixerTime - T). mixer.setTime(t) zeroes
//     the mixer's and the actions' times and calls update(t), but keeps each action's enabled flag,
//     loop count, schedule and fades, so it is not a seek once an action has started or finished.
//
// WHAT THIS SCRIPT DOES WITH A SPEC LAYER
//   Every layer gets its own clip object (so the same animation can be used twice) and its own action:
//   cycle -> LoopRepeat, action -> LoopOnce with clampWhenFinished = false; setEffectiveWeight(weight);
//   timeScale = speed. A layer starts at mixer time `start` as if the application called play() then
//   (not before: see --literal-start-at); fade_in -> fadeIn(fade_in) at mixer time start; fade_out
//   (actions) -> fadeOut(fade_out) at mixer time end - fade_out, end = start + duration / speed.
//   Actions are play()ed in the order of their start times (ties: spec order), which is the
//   accumulation order above.
//   Default ("seek") mode: for each sample time t a fresh AnimationMixer on the rest pose; the layers
//   with start <= t are played, scheduled with startAt(start) (so their time is exactly
//   (t - start) * speed), with the fade that would be running at t (fadeOut if t >= end - fade_out,
//   else fadeIn) scheduled at its mixer time; then mixer.setTime(t), root.updateMatrixWorld(true),
//   getWorldPosition. --stream: one mixer advanced with update(dt) through every sample and event time,
//   calling play/fadeIn/fadeOut at their exact mixer times, as an application would; the self-check
//   shows both agree to rounding. --literal-start-at: play every layer at time 0 with startAt(start),
//   which shows three's hold-the-first-frame-before-start behaviour for layers without fade_in.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';
import { fileURLToPath } from 'node:url';
import * as THREE from 'three';

const PROG = 'threejs_mix';
const HERE = path.dirname(fileURLToPath(import.meta.url));

class CliError extends Error {
  constructor(code, where, message) {
    super(message);
    this.code = code; // 1 bad input, 2 usage, 3 I/O
    this.where = where;
  }
}

let verbose = false;
let quiet = false; // the self-check's deliberate edge cases warn; keep its output to the results
function warn(where, message) {
  if (!quiet) process.stderr.write(`${PROG}: warning: ${where}: ${message}\n`);
}
function info(message) {
  if (verbose) process.stderr.write(`${PROG}: ${message}\n`);
}

// ---------------------------------------------------------------------------------------------------
// glTF reading

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

const COMPONENTS = {
  5120: { size: 1, get: 'getInt8', norm: 127, signed: true },
  5121: { size: 1, get: 'getUint8', norm: 255, signed: false },
  5122: { size: 2, get: 'getInt16', norm: 32767, signed: true },
  5123: { size: 2, get: 'getUint16', norm: 65535, signed: false },
  5125: { size: 4, get: 'getUint32', norm: 0, signed: false },
  5126: { size: 4, get: 'getFloat32', norm: 0, signed: true },
};
const TYPE_SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

function loadDocument(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    throw new CliError(3, file, e.message);
  }
  let json;
  let bin = null;
  if (bytes.length >= 12 && bytes.readUInt32LE(0) === GLB_MAGIC) {
    const version = bytes.readUInt32LE(4);
    if (version !== 2) throw new CliError(1, file, `GLB version ${version}, expected 2`);
    const total = Math.min(bytes.readUInt32LE(8), bytes.length);
    let offset = 12;
    let jsonBytes = null;
    while (offset + 8 <= total) {
      const length = bytes.readUInt32LE(offset);
      const type = bytes.readUInt32LE(offset + 4);
      const data = bytes.subarray(offset + 8, offset + 8 + length);
      if (data.length !== length) throw new CliError(1, file, 'GLB chunk runs past the end of the file');
      if (type === CHUNK_JSON && jsonBytes === null) jsonBytes = data;
      else if (type === CHUNK_BIN && bin === null) bin = data;
      offset += 8 + length;
    }
    if (jsonBytes === null) throw new CliError(1, file, 'GLB without a JSON chunk');
    json = parseJson(jsonBytes, file);
  } else {
    json = parseJson(bytes, file);
  }
  const bufferCache = new Map();
  function buffer(index) {
    if (bufferCache.has(index)) return bufferCache.get(index);
    const def = (json.buffers || [])[index];
    const where = `${file}: /buffers/${index}`;
    if (!def) throw new CliError(1, where, 'no such buffer');
    let data;
    if (def.uri === undefined) {
      if (index !== 0 || bin === null) throw new CliError(1, where, 'buffer without uri and no GLB BIN chunk');
      data = bin;
    } else if (def.uri.startsWith('data:')) {
      const comma = def.uri.indexOf(',');
      if (comma < 0) throw new CliError(1, where, 'malformed data URI');
      const meta = def.uri.slice(5, comma);
      const payload = def.uri.slice(comma + 1);
      data = /;base64$/i.test(meta) ? Buffer.from(payload, 'base64') : Buffer.from(decodeURIComponent(payload), 'latin1');
    } else {
      const target = path.resolve(path.dirname(file), decodeURIComponent(def.uri));
      try {
        data = fs.readFileSync(target);
      } catch (e) {
        throw new CliError(3, where, e.message);
      }
    }
    if (typeof def.byteLength === 'number' && data.length < def.byteLength) {
      throw new CliError(1, where, `holds ${data.length} bytes, byteLength says ${def.byteLength}`);
    }
    bufferCache.set(index, data);
    return data;
  }
  return { file, json, buffer };
}

function parseJson(bytes, file) {
  let text = Buffer.from(bytes).toString('utf8');
  if (text.charCodeAt(0) === 0xfeff) text = text.slice(1);
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new CliError(1, file, `not glTF (GLB or JSON): ${e.message}`);
  }
}

// Reads `count` elements of `itemSize` components from a bufferView into a Float64Array (normalized
// integers converted per the glTF spec).
function readElements(doc, viewIndex, byteOffset, componentType, itemSize, count, normalized, where) {
  const comp = COMPONENTS[componentType];
  if (!comp) throw new CliError(1, where, `unknown componentType ${componentType}`);
  const view = (doc.json.bufferViews || [])[viewIndex];
  if (!view) throw new CliError(1, where, `no bufferView ${viewIndex}`);
  const buf = doc.buffer(view.buffer);
  const elementSize = comp.size * itemSize;
  const stride = view.byteStride || elementSize;
  const start = (view.byteOffset || 0) + (byteOffset || 0);
  const viewEnd = (view.byteOffset || 0) + view.byteLength;
  if (count > 0 && start + stride * (count - 1) + elementSize > Math.min(viewEnd, buf.length)) {
    throw new CliError(1, where, 'accessor runs past the end of its bufferView');
  }
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.length);
  const out = new Float64Array(count * itemSize);
  for (let i = 0; i < count; ++i) {
    for (let c = 0; c < itemSize; ++c) {
      let v = dv[comp.get](start + i * stride + c * comp.size, true);
      if (normalized && comp.norm) v = comp.signed ? Math.max(v / comp.norm, -1) : v / comp.norm;
      out[i * itemSize + c] = v;
    }
  }
  return out;
}

function readAccessor(doc, index) {
  const where = `${doc.file}: /accessors/${index}`;
  const acc = (doc.json.accessors || [])[index];
  if (!acc) throw new CliError(1, where, 'no such accessor');
  const itemSize = TYPE_SIZES[acc.type];
  if (!itemSize) throw new CliError(1, where, `unknown type ${acc.type}`);
  const count = acc.count;
  const data = acc.bufferView === undefined
    ? new Float64Array(count * itemSize)
    : readElements(doc, acc.bufferView, acc.byteOffset, acc.componentType, itemSize, count, acc.normalized, where);
  if (acc.sparse) {
    const s = acc.sparse;
    const indices = readElements(doc, s.indices.bufferView, s.indices.byteOffset, s.indices.componentType, 1, s.count, false, `${where}/sparse/indices`);
    const values = readElements(doc, s.values.bufferView, s.values.byteOffset, acc.componentType, itemSize, s.count, acc.normalized, `${where}/sparse/values`);
    for (let i = 0; i < s.count; ++i) {
      const k = indices[i];
      if (k >= count) throw new CliError(1, `${where}/sparse/indices`, `index ${k} >= count ${count}`);
      for (let c = 0; c < itemSize; ++c) data[k * itemSize + c] = values[i * itemSize + c];
    }
  }
  return { data, itemSize, count };
}

// ---------------------------------------------------------------------------------------------------
// Scene graph and clips

function nodeLabel(def, index) {
  return typeof def.name === 'string' && def.name !== '' ? def.name : `node${index}`;
}

function buildScene(doc) {
  const defs = doc.json.nodes || [];
  const objects = defs.map((def, i) => {
    const o = new THREE.Object3D();
    o.name = nodeLabel(def, i);
    if (Array.isArray(def.matrix)) {
      new THREE.Matrix4().fromArray(def.matrix).decompose(o.position, o.quaternion, o.scale);
    } else {
      if (def.translation) o.position.fromArray(def.translation);
      if (def.rotation) o.quaternion.fromArray(def.rotation);
      if (def.scale) o.scale.fromArray(def.scale);
    }
    return o;
  });
  const parent = new Array(defs.length).fill(-1);
  defs.forEach((def, i) => {
    for (const c of def.children || []) {
      if (!(c >= 0 && c < defs.length)) throw new CliError(1, `${doc.file}: /nodes/${i}/children`, `no node ${c}`);
      if (parent[c] !== -1 || c === i) throw new CliError(1, `${doc.file}: /nodes/${i}/children`, `node ${c} has two parents`);
      parent[c] = i;
      objects[i].add(objects[c]);
    }
  });
  for (let i = 0; i < defs.length; ++i) { // cycle check
    const seen = new Set();
    for (let j = i; j !== -1; j = parent[j]) {
      if (seen.has(j)) throw new CliError(1, `${doc.file}: /nodes/${i}`, 'node hierarchy has a cycle');
      seen.add(j);
    }
  }
  const root = new THREE.Object3D(); // the mixer root; its own name and uuid are never track targets
  objects.forEach((o, i) => { if (parent[i] === -1) root.add(o); });

  // Output keys: the glTF name (or node<index>); a repeated name gets "#<index>" appended.
  const count = new Map();
  objects.forEach((o) => count.set(o.name, (count.get(o.name) || 0) + 1));
  const used = new Set();
  const keys = objects.map((o, i) => {
    let key = o.name;
    if (used.has(key)) {
      key = `${o.name}#${i}`;
      warn(`${doc.file}: /nodes/${i}`, `node name "${o.name}" is used twice; its output key is "${key}"`);
    }
    used.add(key);
    return key;
  });
  // Track target names: the node name when PropertyBinding can parse it and it is unique, else the
  // Object3D's uuid (PropertyBinding.findNode matches name or uuid; GLTFLoader uses the uuid for
  // unnamed nodes too).
  const bindNames = objects.map((o) => (
    count.get(o.name) === 1 && THREE.PropertyBinding.sanitizeNodeName(o.name) === o.name ? o.name : o.uuid));
  const rest = objects.map((o) => ({ p: o.position.clone(), q: o.quaternion.clone(), s: o.scale.clone() }));
  const resetToRest = () => objects.forEach((o, i) => {
    o.position.copy(rest[i].p);
    o.quaternion.copy(rest[i].q);
    o.scale.copy(rest[i].s);
  });
  return { root, objects, keys, bindNames, parent, resetToRest };
}

// glTF CUBICSPLINE (glTF 2.0 Appendix C): output layout per key [inTangent, value, outTangent].
class GltfCubicSplineInterpolant extends THREE.Interpolant {
  copySampleValue_(index) { // before the first / after the last key: the key's value
    const result = this.resultBuffer;
    const n = this.valueSize;
    const offset = index * n * 3 + n;
    for (let i = 0; i < n; ++i) result[i] = this.sampleValues[offset + i];
    return result;
  }

  interpolate_(i1, t0, t, t1) {
    const result = this.resultBuffer;
    const v = this.sampleValues;
    const n = this.valueSize;
    const td = t1 - t0;
    const p = (t - t0) / td;
    const p2 = p * p;
    const p3 = p2 * p;
    const h00 = 2 * p3 - 3 * p2 + 1;
    const h10 = p3 - 2 * p2 + p;
    const h01 = -2 * p3 + 3 * p2;
    const h11 = p3 - p2;
    const o1 = i1 * n * 3;
    const o0 = o1 - n * 3;
    for (let i = 0; i < n; ++i) {
      const vk = v[o0 + n + i];
      const bk = v[o0 + 2 * n + i] * td; // out-tangent of key k
      const vk1 = v[o1 + n + i];
      const ak1 = v[o1 + i] * td; // in-tangent of key k+1
      result[i] = h00 * vk + h10 * bk + h01 * vk1 + h11 * ak1;
    }
    return result;
  }
}

class GltfCubicSplineQuaternionInterpolant extends GltfCubicSplineInterpolant {
  interpolate_(i1, t0, t, t1) {
    const r = super.interpolate_(i1, t0, t, t1);
    const len = Math.hypot(r[0], r[1], r[2], r[3]) || 1;
    for (let i = 0; i < 4; ++i) r[i] /= len;
    return r;
  }
}

function cubicSplineFactory(result) {
  const Type = this instanceof THREE.QuaternionKeyframeTrack ? GltfCubicSplineQuaternionInterpolant : GltfCubicSplineInterpolant;
  return new Type(this.times, this.values, this.getValueSize() / 3, result);
}

const PATHS = {
  translation: { prop: 'position', size: 3 },
  rotation: { prop: 'quaternion', size: 4 },
  scale: { prop: 'scale', size: 3 },
};

// Decoded channels of one glTF animation (shared by the clip builder and the self-check's own FK).
function readAnimation(doc, animIndex) {
  const anim = doc.json.animations[animIndex];
  const where = `${doc.file}: /animations/${animIndex}`;
  const channels = [];
  const seen = new Set();
  (anim.channels || []).forEach((ch, ci) => {
    const target = ch.target || {};
    if (target.node === undefined) return; // e.g. KHR_animation_pointer: nothing for positions
    const p = PATHS[target.path];
    if (!p) return; // weights: morph targets do not move nodes
    const sampler = (anim.samplers || [])[ch.sampler];
    if (!sampler) throw new CliError(1, `${where}/channels/${ci}`, `no sampler ${ch.sampler}`);
    const interpolation = sampler.interpolation || 'LINEAR';
    if (!['LINEAR', 'STEP', 'CUBICSPLINE'].includes(interpolation)) {
      throw new CliError(1, `${where}/samplers/${ch.sampler}`, `unknown interpolation ${interpolation}`);
    }
    const input = readAccessor(doc, sampler.input);
    const output = readAccessor(doc, sampler.output);
    const keys = input.count;
    const expected = keys * p.size * (interpolation === 'CUBICSPLINE' ? 3 : 1);
    if (keys === 0) throw new CliError(1, `${where}/samplers/${ch.sampler}`, 'sampler without keys');
    if (output.data.length !== expected) {
      throw new CliError(1, `${where}/samplers/${ch.sampler}`, `output has ${output.data.length} numbers, expected ${expected}`);
    }
    const id = `${target.node}/${target.path}`;
    if (seen.has(id)) warn(`${where}/channels/${ci}`, `second channel for node ${target.node} ${target.path}: three.js accumulates both`);
    seen.add(id);
    channels.push({ node: target.node, path: target.path, prop: p.prop, size: p.size, interpolation, times: input.data, values: output.data });
  });
  return { name: anim.name, channels };
}

function buildClip(scene, animation) {
  const tracks = animation.channels.map((ch) => {
    const Type = ch.path === 'rotation' ? THREE.QuaternionKeyframeTrack : THREE.VectorKeyframeTrack;
    const track = new Type(`${scene.bindNames[ch.node]}.${ch.prop}`, ch.times, ch.values,
      ch.interpolation === 'STEP' ? THREE.InterpolateDiscrete : THREE.InterpolateLinear);
    if (ch.interpolation === 'CUBICSPLINE') track.createInterpolant = cubicSplineFactory;
    return track;
  });
  return new THREE.AnimationClip(animation.name || '', -1, tracks); // -1: duration = last key time
}

// ---------------------------------------------------------------------------------------------------
// Spec

function findAnimation(doc, ref, where) {
  const anims = doc.json.animations || [];
  if (typeof ref === 'number') {
    if (Number.isInteger(ref) && ref >= 0 && ref < anims.length) return ref;
    throw new CliError(1, where, `no animation ${ref}`);
  }
  if (typeof ref !== 'string') throw new CliError(1, where, 'animation must be a name or an index');
  const matches = anims.map((a, i) => (a.name === ref ? i : -1)).filter((i) => i >= 0);
  if (matches.length === 0) {
    throw new CliError(1, where, `no animation named "${ref}" (have: ${anims.map((a) => JSON.stringify(a.name || '')).join(', ')})`);
  }
  if (matches.length > 1) warn(where, `${matches.length} animations are named "${ref}"; using the first`);
  return matches[0];
}

const LAYER_KEYS = ['animation', 'mode', 'weight', 'start', 'fade_in', 'fade_out', 'speed'];

function normalizeSpec(spec, where) {
  if (spec === null || typeof spec !== 'object' || Array.isArray(spec)) throw new CliError(1, where, 'spec must be a JSON object');
  for (const k of Object.keys(spec)) if (!['duration', 'fps', 'layers'].includes(k)) warn(where, `unknown key "${k}" ignored`);
  const num = (v, name, w, def, ok, what) => {
    if (v === undefined && def !== undefined) return def;
    if (typeof v !== 'number' || !Number.isFinite(v) || !ok(v)) throw new CliError(1, w, `"${name}" must be ${what}`);
    return v;
  };
  const duration = num(spec.duration, 'duration', `${where}: /duration`, undefined, (v) => v >= 0, 'a number >= 0');
  const fps = num(spec.fps, 'fps', `${where}: /fps`, 30, (v) => v > 0, 'a number > 0');
  if (!Array.isArray(spec.layers)) throw new CliError(1, `${where}: /layers`, '"layers" must be an array');
  const layers = spec.layers.map((l, i) => {
    const w = `${where}: /layers/${i}`;
    if (l === null || typeof l !== 'object') throw new CliError(1, w, 'a layer must be an object');
    for (const k of Object.keys(l)) if (!LAYER_KEYS.includes(k)) warn(w, `unknown key "${k}" ignored`);
    const mode = l.mode === undefined ? 'cycle' : l.mode;
    if (mode !== 'cycle' && mode !== 'action') throw new CliError(1, `${w}/mode`, '"mode" must be "cycle" or "action"');
    const layer = {
      animation: l.animation,
      mode,
      weight: num(l.weight, 'weight', `${w}/weight`, 1, (v) => v >= 0, 'a number >= 0'),
      start: num(l.start, 'start', `${w}/start`, 0, (v) => v >= 0, 'a number >= 0'),
      fade_in: num(l.fade_in, 'fade_in', `${w}/fade_in`, 0, (v) => v >= 0, 'a number >= 0'),
      fade_out: num(l.fade_out, 'fade_out', `${w}/fade_out`, 0, (v) => v >= 0, 'a number >= 0'),
      speed: num(l.speed, 'speed', `${w}/speed`, 1, (v) => v >= 0, 'a number >= 0'),
    };
    if (mode === 'cycle' && layer.fade_out > 0) {
      warn(`${w}/fade_out`, 'fade_out applies to actions only; ignored for a cycle');
      layer.fade_out = 0;
    }
    return layer;
  });
  return { duration, fps, layers };
}

function loadSpec(file) {
  let text;
  try {
    text = file === '-' ? fs.readFileSync(0, 'utf8') : fs.readFileSync(file, 'utf8');
  } catch (e) {
    throw new CliError(3, file, e.message);
  }
  let spec;
  try {
    spec = JSON.parse(text);
  } catch (e) {
    throw new CliError(1, file, `spec is not JSON: ${e.message}`);
  }
  return normalizeSpec(spec, file);
}

// ---------------------------------------------------------------------------------------------------
// Playing the layers with AnimationMixer

function prepare(doc, scene, spec, where) {
  const layers = spec.layers.map((l, i) => {
    const animIndex = findAnimation(doc, l.animation, `${where}: /layers/${i}/animation`);
    const animation = readAnimation(doc, animIndex);
    const clip = buildClip(scene, animation); // one clip per layer: clipAction caches by clip
    if (!(clip.duration > 0)) {
      throw new CliError(1, `${doc.file}: /animations/${animIndex}`, `animation "${animation.name || ''}" lasts 0 s; three.js cannot play it (LoopRepeat gives NaN, LoopOnce ends at once)`);
    }
    const span = l.speed > 0 ? clip.duration / l.speed : Infinity; // mixer seconds the action runs
    const end = l.start + span;
    return { ...l, index: i, animIndex, animation, clip, end, fadeOutStart: end - l.fade_out };
  });
  // play() order = accumulation order: by start, ties in spec order (Array.prototype.sort is stable).
  const playOrder = [...layers].sort((a, b) => a.start - b.start);
  for (const L of layers) {
    info(`layer ${L.index}: "${L.clip.name}" ${L.mode} clip ${L.clip.duration}s weight ${L.weight} speed ${L.speed} start ${L.start}` +
      (L.mode === 'action' ? ` end ${L.end}` : '') + (L.fade_in ? ` fade_in ${L.fade_in}` : '') + (L.fade_out ? ` fade_out from ${L.fadeOutStart}` : ''));
    if (L.mode === 'action' && L.fade_in + L.fade_out > L.end - L.start) {
      warn(`${where}: /layers/${L.index}`, 'fade_in and fade_out overlap; three.js restarts the weight ramp from 1 when the fade-out begins');
    }
  }
  return { layers, playOrder };
}

function makeAction(mixer, L) {
  const action = mixer.clipAction(L.clip);
  action.setLoop(L.mode === 'cycle' ? THREE.LoopRepeat : THREE.LoopOnce, Infinity);
  action.clampWhenFinished = false;
  action.setEffectiveTimeScale(L.speed);
  action.setEffectiveWeight(L.weight);
  return action;
}

// Schedules a fade whose ramp starts at mixer time `at` (_scheduleFading reads mixer.time as "now").
function fadeAt(mixer, at, fn) {
  const saved = mixer.time;
  mixer.time = at;
  fn();
  mixer.time = saved;
}

function readPositions(scene) {
  scene.root.updateMatrixWorld(true);
  const v = new THREE.Vector3();
  return scene.objects.map((o) => {
    o.getWorldPosition(v);
    return [v.x, v.y, v.z];
  });
}

function sampleTimes(spec) {
  const n = Math.round(spec.duration * spec.fps);
  const times = [];
  for (let i = 0; i <= n; ++i) times.push(i / spec.fps);
  return times;
}

// Default mode: a fresh mixer for every sample, one update from 0 to t.
function playSeek(scene, prepared, times, options) {
  return times.map((t) => {
    scene.resetToRest();
    const mixer = new THREE.AnimationMixer(scene.root);
    for (const L of prepared.playOrder) {
      if (t < L.start && !options.literalStartAt) continue; // not play()ed yet
      const action = makeAction(mixer, L);
      action.startAt(L.start);
      if (L.mode === 'action' && L.fade_out > 0 && t >= L.fadeOutStart) {
        fadeAt(mixer, L.fadeOutStart, () => action.fadeOut(L.fade_out));
      } else if (L.fade_in > 0) {
        fadeAt(mixer, L.start, () => action.fadeIn(L.fade_in));
      }
      action.play();
    }
    mixer.setTime(t); // fresh mixer: setTime(t) == update(t) from 0
    return readPositions(scene);
  });
}

// --stream: one mixer, advanced like an application's render loop, events at their exact times.
function playStream(scene, prepared, times, options) {
  scene.resetToRest();
  const mixer = new THREE.AnimationMixer(scene.root);
  const events = [];
  for (const L of prepared.playOrder) {
    const action = makeAction(mixer, L);
    if (options.literalStartAt) {
      action.startAt(L.start).play();
      if (L.fade_in > 0) events.push({ t: L.start, run: () => action.fadeIn(L.fade_in) });
    } else {
      events.push({ t: L.start, run: () => { action.play(); if (L.fade_in > 0) action.fadeIn(L.fade_in); } });
    }
    if (L.mode === 'action' && L.fade_out > 0 && Number.isFinite(L.fadeOutStart)) {
      events.push({ t: L.fadeOutStart, run: () => action.fadeOut(L.fade_out) });
    }
  }
  events.sort((a, b) => a.t - b.t); // stable: play order kept for equal times
  const points = [...new Set([...times, ...events.map((e) => e.t)])].sort((a, b) => a - b);
  const wanted = new Set(times);
  const out = new Map();
  let now = 0;
  let e = 0;
  let updated = false;
  for (const p of points) {
    if (p > now) {
      mixer.update(p - now);
      mixer.time = p; // keep the mixer clock exact (fades and startAt read it)
      now = p;
      updated = true;
    }
    let fired = false;
    while (e < events.length && events[e].t <= p) {
      events[e].run();
      fired = true;
      ++e;
    }
    // re-evaluate at p with the events applied (dt 0 advances nothing); also the first frame
    if (fired || !updated) { mixer.update(0); updated = true; }
    if (wanted.has(p)) out.set(p, readPositions(scene));
  }
  return times.map((t) => out.get(t));
}

function play(doc, spec, options, where) {
  const scene = buildScene(doc);
  const prepared = prepare(doc, scene, spec, where);
  const times = sampleTimes(spec);
  const frames = (options.stream ? playStream : playSeek)(scene, prepared, times, options);
  const nodes = {};
  scene.keys.forEach((key, i) => { nodes[key] = frames.map((f) => f[i]); });
  return { times, nodes, scene, prepared };
}

// ---------------------------------------------------------------------------------------------------
// Self-check: an independent evaluation (plain arithmetic, no three.js) of the glTF FK and of the
// blending rules written above, compared with what AnimationMixer gives.

const V = {
  lerp: (a, b, t) => a.map((x, i) => x * (1 - t) + b[i] * t),
  dot: (a, b) => a.reduce((s, x, i) => s + x * b[i], 0),
  normalize: (a) => { const l = Math.hypot(...a) || 1; return a.map((x) => x / l); },
};

function slerp(a, b, t) { // shortest-path spherical interpolation of unit quaternions
  let d = V.dot(a, b);
  let bb = b;
  if (d < 0) { d = -d; bb = b.map((x) => -x); }
  if (d > 1 - 1e-12) return V.normalize(V.lerp(a, bb, t));
  const th = Math.acos(Math.min(1, d));
  const s0 = Math.sin((1 - t) * th) / Math.sin(th);
  const s1 = Math.sin(t * th) / Math.sin(th);
  return V.normalize(a.map((x, i) => x * s0 + bb[i] * s1));
}

function sampleChannel(ch, t) {
  const { times, values, size } = ch;
  const n = times.length;
  const cubic = ch.interpolation === 'CUBICSPLINE';
  const key = (k) => (cubic ? values.slice((3 * k + 1) * size, (3 * k + 2) * size) : values.slice(k * size, (k + 1) * size));
  const quat = ch.path === 'rotation';
  const fix = (v) => Array.from(quat ? V.normalize(Array.from(v)) : v);
  if (t <= times[0] || n === 1) return fix(key(0));
  if (t >= times[n - 1]) return fix(key(n - 1));
  let k = 0;
  while (!(t >= times[k] && t < times[k + 1])) ++k;
  const td = times[k + 1] - times[k];
  const u = (t - times[k]) / td;
  if (ch.interpolation === 'STEP') return fix(key(k));
  if (ch.interpolation === 'LINEAR') {
    return quat ? slerp(Array.from(key(k)), Array.from(key(k + 1)), u) : V.lerp(Array.from(key(k)), Array.from(key(k + 1)), u);
  }
  const out = [];
  for (let i = 0; i < size; ++i) {
    const vk = values[(3 * k + 1) * size + i];
    const bk = values[(3 * k + 2) * size + i];
    const vk1 = values[(3 * (k + 1) + 1) * size + i];
    const ak1 = values[3 * (k + 1) * size + i];
    out.push((2 * u ** 3 - 3 * u ** 2 + 1) * vk + td * (u ** 3 - 2 * u ** 2 + u) * bk + (-2 * u ** 3 + 3 * u ** 2) * vk1 + td * (u ** 3 - u ** 2) * ak1);
  }
  return quat ? V.normalize(out) : out;
}

function restTRS(def) {
  if (Array.isArray(def.matrix)) {
    const m = def.matrix;
    const sx = Math.hypot(m[0], m[1], m[2]);
    const sy = Math.hypot(m[4], m[5], m[6]);
    const sz = Math.hypot(m[8], m[9], m[10]);
    const r = [m[0] / sx, m[1] / sx, m[2] / sx, m[4] / sy, m[5] / sy, m[6] / sy, m[8] / sz, m[9] / sz, m[10] / sz];
    // rotation matrix (column-major r) to quaternion
    const [m00, m10, m20, m01, m11, m21, m02, m12, m22] = r;
    const tr = m00 + m11 + m22;
    let q;
    if (tr > 0) { const s = 0.5 / Math.sqrt(tr + 1); q = [(m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s]; }
    else if (m00 > m11 && m00 > m22) { const s = 2 * Math.sqrt(1 + m00 - m11 - m22); q = [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s]; }
    else if (m11 > m22) { const s = 2 * Math.sqrt(1 + m11 - m00 - m22); q = [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s]; }
    else { const s = 2 * Math.sqrt(1 + m22 - m00 - m11); q = [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s]; }
    return { translation: [m[12], m[13], m[14]], rotation: q, scale: [sx, sy, sz] };
  }
  return { translation: def.translation || [0, 0, 0], rotation: def.rotation || [0, 0, 0, 1], scale: def.scale || [1, 1, 1] };
}

function trsMatrix({ translation: t, rotation: q, scale: s }) { // column-major 4x4
  const [x, y, z, w] = q;
  return [
    (1 - 2 * (y * y + z * z)) * s[0], 2 * (x * y + z * w) * s[0], 2 * (x * z - y * w) * s[0], 0,
    2 * (x * y - z * w) * s[1], (1 - 2 * (x * x + z * z)) * s[1], 2 * (y * z + x * w) * s[1], 0,
    2 * (x * z + y * w) * s[2], 2 * (y * z - x * w) * s[2], (1 - 2 * (x * x + y * y)) * s[2], 0,
    t[0], t[1], t[2], 1,
  ];
}

function matMul(a, b) {
  const r = new Array(16).fill(0);
  for (let c = 0; c < 4; ++c) for (let row = 0; row < 4; ++row) for (let k = 0; k < 4; ++k) r[c * 4 + row] += a[k * 4 + row] * b[c * 4 + k];
  return r;
}

function worldPositions(doc, parent, locals) {
  const world = new Array(locals.length);
  const get = (i) => {
    if (!world[i]) world[i] = parent[i] === -1 ? trsMatrix(locals[i]) : matMul(get(parent[i]), trsMatrix(locals[i]));
    return world[i];
  };
  return locals.map((_, i) => { const m = get(i); return [m[12], m[13], m[14]]; });
}

// The rules of the header comment, evaluated directly.
function modelFrames(doc, scene, prepared, times, options) {
  const defs = doc.json.nodes || [];
  const rest = defs.map(restTRS);
  return times.map((t) => {
    const acc = rest.map(() => ({ translation: null, rotation: null, scale: null }));
    for (const L of prepared.playOrder) {
      const D = L.clip.duration;
      const started = t >= L.start;
      if (!started && !options.literalStartAt) continue;
      let local = started ? (t - L.start) * L.speed : 0;
      if (L.mode === 'action' && local >= D) continue; // finished: disabled
      if (L.mode === 'cycle' && local >= D) local -= D * Math.floor(local / D);
      let f = 1;
      if (L.mode === 'action' && L.fade_out > 0 && t >= L.fadeOutStart) f = Math.max(0, 1 - (t - L.fadeOutStart) / L.fade_out);
      else if (L.fade_in > 0) f = Math.min(1, Math.max(0, (t - L.start) / L.fade_in));
      const w = L.weight * f;
      if (!(w > 0)) continue;
      for (const ch of L.animation.channels) {
        const v = sampleChannel(ch, local);
        const a = acc[ch.node];
        if (a[ch.path] === null) a[ch.path] = { v, W: w };
        else {
          a[ch.path].W += w;
          const u = w / a[ch.path].W;
          a[ch.path].v = ch.path === 'rotation' ? slerp(a[ch.path].v, v, u) : V.lerp(a[ch.path].v, v, u);
        }
      }
    }
    const locals = rest.map((r, i) => {
      const out = {};
      for (const p of ['translation', 'rotation', 'scale']) {
        const a = acc[i][p];
        if (a === null) out[p] = r[p];
        else if (a.W < 1) out[p] = p === 'rotation' ? slerp(a.v, r[p], 1 - a.W) : V.lerp(a.v, r[p], 1 - a.W);
        else out[p] = a.v;
      }
      return out;
    });
    return worldPositions(doc, scene.parent, locals);
  });
}

function maxDiff(framesA, framesB) {
  let m = 0;
  framesA.forEach((f, i) => f.forEach((p, j) => p.forEach((x, k) => { m = Math.max(m, Math.abs(x - framesB[i][j][k])); })));
  return m;
}

function framesOf(result) {
  return result.times.map((_, i) => result.scene.keys.map((k) => result.nodes[k][i]));
}

// A small glTF exercising what Fox and walker do not: STEP, CUBICSPLINE (vector and quaternion),
// normalized int16 rotations, a sparse accessor, a matrix node, an unnamed node, a name with a dot,
// a first key after 0. Written as .gltf + .bin, .gltf with a data URI, and .glb.
function writeSyntheticAssets(dir) {
  const parts = [];
  let length = 0;
  const views = [];
  const accessors = [];
  const add = (array, componentType, type, count, extra = {}) => {
    const bytes = Buffer.from(array.buffer, array.byteOffset, array.byteLength);
    const pad = (4 - (length % 4)) % 4;
    if (pad) { parts.push(Buffer.alloc(pad)); length += pad; }
    views.push({ buffer: 0, byteOffset: length, byteLength: bytes.length });
    parts.push(bytes);
    length += bytes.length;
    accessors.push({ bufferView: views.length - 1, componentType, type, count, ...extra });
    return accessors.length - 1;
  };
  const f32 = (a) => new Float32Array(a);
  const q = (axis, angle) => { const s = Math.sin(angle / 2); const n = Math.hypot(...axis); return [axis[0] / n * s, axis[1] / n * s, axis[2] / n * s, Math.cos(angle / 2)]; };
  const tA = add(f32([0, 0.5, 1.2]), 5126, 'SCALAR', 3, { min: [0], max: [1.2] });
  const stepOut = add(f32([0, 0, 0, 0.3, 0.1, 0, -0.2, 0.2, 0.1]), 5126, 'VEC3', 3);
  const rq = [q([0, 0, 1], 0), q([0, 0, 1], 1.1), q([1, 1, 0], -0.7)];
  const cubicRot = add(f32([
    0, 0, 0, 0, ...rq[0], 0.1, 0.9, 0, 0.3,
    0.2, 0, 0.5, 0, ...rq[1], 0.3, -0.2, 0.1, 0.2,
    -0.4, 0.1, 0, 0, ...rq[2], 0, 0, 0, 0,
  ]), 5126, 'VEC4', 9);
  const cubicPos = add(f32([0, 0, 0, 1, 0, 0, 0, 2, 0.5, -1, 1, 0, 0, 1.5, 0, 0, 0, 0, 0, 0, 0, 0.5, 0.5, 0.5, 1, 0, 0]), 5126, 'VEC3', 9);
  const tS = add(f32([0.2, 0.8]), 5126, 'SCALAR', 2, { min: [0.2], max: [0.8] });
  const scaleOut = add(f32([1, 1, 1, 1.5, 0.5, 2]), 5126, 'VEC3', 2);
  const tipOut = add(f32([0, 0, 1, 0.5, 0, 1.5]), 5126, 'VEC3', 2);
  const tB = add(f32([0, 0.4, 0.9, 1.6]), 5126, 'SCALAR', 4, { min: [0], max: [1.6] });
  const bq = [q([1, 0, 0], 0.2), q([0, 1, 0], 1.9), q([0, 1, 1], -2.5), q([1, 0, 0], 0.2)];
  const i16 = new Int16Array(bq.flat().map((x) => Math.round(x * 32767)));
  const normRot = add(i16, 5122, 'VEC4', 4, { normalized: true });
  const base = add(f32([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]), 5126, 'VEC3', 4);
  const sparseIdx = add(new Uint16Array([1, 2]), 5123, 'SCALAR', 2);
  const sparseVal = add(f32([0, 0.4, -0.3, 0.6, 0.2, 0.3]), 5126, 'VEC3', 2);
  accessors[base].sparse = { count: 2, indices: { bufferView: accessors[sparseIdx].bufferView, componentType: 5123 }, values: { bufferView: accessors[sparseVal].bufferView } };
  const bin = Buffer.concat(parts);
  const padded = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  const c = Math.cos(0.4);
  const s = Math.sin(0.4);
  const json = {
    asset: { version: '2.0', generator: 'threejs_mix self-check' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [
      { name: 'Root', children: [1, 3], translation: [0, 1, 0] },
      { name: 'Arm.L', children: [2], translation: [0.5, 0, 0], rotation: q([0, 1, 0], 0.3) },
      { children: [], translation: [0, 1, 0], scale: [1, 2, 1] },
      { name: 'Mat', children: [4], matrix: [c * 2, s * 2, 0, 0, -s * 2, c * 2, 0, 0, 0, 0, 2, 0, -0.5, 0.25, 0.1, 1] },
      { name: 'Tip', translation: [0, 0, 1] },
    ],
    animations: [
      {
        name: 'A',
        samplers: [
          { input: tA, output: stepOut, interpolation: 'STEP' },
          { input: tA, output: cubicRot, interpolation: 'CUBICSPLINE' },
          { input: tS, output: scaleOut },
          { input: tS, output: tipOut, interpolation: 'LINEAR' },
          { input: tA, output: cubicPos, interpolation: 'CUBICSPLINE' },
        ],
        channels: [
          { sampler: 0, target: { node: 0, path: 'translation' } },
          { sampler: 1, target: { node: 1, path: 'rotation' } },
          { sampler: 2, target: { node: 2, path: 'scale' } },
          { sampler: 3, target: { node: 4, path: 'translation' } },
          { sampler: 4, target: { node: 2, path: 'translation' } },
        ],
      },
      {
        name: 'B',
        samplers: [{ input: tB, output: normRot }, { input: tB, output: base }],
        channels: [{ sampler: 0, target: { node: 1, path: 'rotation' } }, { sampler: 1, target: { node: 0, path: 'translation' } }],
      },
    ],
    accessors,
    bufferViews: views,
  };
  const files = [];
  const ext = structuredClone(json);
  ext.buffers = [{ uri: 'synthetic%20data.bin', byteLength: bin.length }];
  fs.writeFileSync(path.join(dir, 'synthetic data.bin'), bin);
  fs.writeFileSync(path.join(dir, 'synthetic-external.gltf'), JSON.stringify(ext));
  files.push(path.join(dir, 'synthetic-external.gltf'));
  const emb = structuredClone(json);
  emb.buffers = [{ uri: `data:application/octet-stream;base64,${bin.toString('base64')}`, byteLength: bin.length }];
  fs.writeFileSync(path.join(dir, 'synthetic-embedded.gltf'), JSON.stringify(emb));
  files.push(path.join(dir, 'synthetic-embedded.gltf'));
  const glbJson = structuredClone(json);
  glbJson.buffers = [{ byteLength: bin.length }];
  let jsonChunk = Buffer.from(JSON.stringify(glbJson), 'utf8');
  jsonChunk = Buffer.concat([jsonChunk, Buffer.alloc((4 - (jsonChunk.length % 4)) % 4, 0x20)]);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(GLB_MAGIC, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + jsonChunk.length + 8 + padded.length, 8);
  const ch = (type, data) => { const h = Buffer.alloc(8); h.writeUInt32LE(data.length, 0); h.writeUInt32LE(type, 4); return Buffer.concat([h, data]); };
  fs.writeFileSync(path.join(dir, 'synthetic.glb'), Buffer.concat([header, ch(CHUNK_JSON, jsonChunk), ch(CHUNK_BIN, padded)]));
  files.push(path.join(dir, 'synthetic.glb'));
  return files;
}

function selfCheck(fileArgs) {
  let passed = 0;
  let failed = 0;
  const report = (ok, what, detail) => {
    if (ok) ++passed; else ++failed;
    process.stdout.write(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? `: ${detail}` : ''}\n`);
  };
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'threejs-mix-'));
  try {
    const synthetic = writeSyntheticAssets(tmp);
    const defaults = [path.resolve(HERE, '../../samples/walker.gltf'), path.resolve(HERE, '../../../shared/assets/Fox/glTF-Binary/Fox.glb')];
    const files = fileArgs.length ? fileArgs : [...synthetic, ...defaults.filter((f) => fs.existsSync(f))];
    // The three encodings of the synthetic file must play identically.
    if (!fileArgs.length) {
      const spec = normalizeSpec({ duration: 2, fps: 30, layers: [{ animation: 'A', mode: 'cycle' }, { animation: 'B', mode: 'action', weight: 0.5, start: 0.2 }] }, 'self-check');
      const outs = synthetic.map((f) => JSON.stringify(play(loadDocument(f), spec, {}, 'self-check').nodes));
      report(outs.every((o) => o === outs[0]), 'synthetic .gltf+.bin, data-URI .gltf and .glb give identical output');
    }
    for (const file of files) {
      const doc = loadDocument(file);
      const scene = buildScene(doc);
      const anims = (doc.json.animations || []).map((a, i) => ({ name: a.name, i, clip: buildClip(scene, readAnimation(doc, i)) }));
      const name = path.basename(file);
      let extent = 1;
      for (const p of readPositions(scene)) extent = Math.max(extent, Math.hypot(...p));
      const tol = 1e-5 * extent;
      const check = (label, specObj, options = {}) => {
        const spec = normalizeSpec(specObj, 'self-check');
        const res = play(doc, spec, options, 'self-check');
        const frames = framesOf(res);
        const model = modelFrames(doc, res.scene, res.prepared, res.times, options);
        const d = maxDiff(frames, model);
        report(d <= tol, `${name}: ${label}: three.js AnimationMixer vs independent FK+blend`, `max |diff| ${d.toExponential(2)} (tol ${tol.toExponential(1)})`);
        // An action's exact end time is excluded: whether its time reaches the clip duration there
        // (and it is switched off) depends on how the mixer time was summed. The tolerance is float32
        // level: at a key time three returns the stored (not exactly unit) quaternion, an ulp before it
        // a renormalized one.
        const streamed = framesOf(play(doc, spec, { ...options, stream: true }, 'self-check'));
        const ends = res.prepared.layers.filter((L) => L.mode === 'action').map((L) => L.end);
        const keep = res.times.map((t) => !ends.some((end) => Math.abs(t - end) < 1e-9));
        const ds = maxDiff(frames.filter((_, i) => keep[i]), streamed.filter((_, i) => keep[i]));
        const skipped = keep.filter((k) => !k).length;
        report(ds <= 1e-6 * extent, `${name}: ${label}: seek mode vs --stream`, `max |diff| ${ds.toExponential(2)}${skipped ? ` (${skipped} sample at an action's end skipped)` : ''}`);
        return res;
      };
      for (const a of anims) {
        const D = a.clip.duration;
        const ref = a.name === undefined ? a.i : a.name;
        check(`"${a.name}" cycle, weight 1 (D=${D.toFixed(4)})`, { duration: 2.5 * D, fps: 30, layers: [{ animation: ref, mode: 'cycle', weight: 1 }] });
        const periodic = periodicityDiff(doc, ref);
        report(periodic <= tol, `${name}: "${a.name}" cycle: pose(t) == pose(t + ${D.toFixed(4)})`, `max |diff| ${periodic.toExponential(2)}`);
        // start/speed chosen so that no sample's local time (t - start) * speed falls exactly on a key
        // time (a STEP key is a discontinuity, decided by the last bit of the time in three.js)
        check(`"${a.name}" action, start 0.31, speed 1.45`, { duration: 0.31 + D / 1.45 + 0.3, fps: 30, layers: [{ animation: ref, mode: 'action', start: 0.31, speed: 1.45 }] });
      }
      if (anims.length >= 2) {
        const pick = (want, k) => { const f = anims.find((a) => a.name === want); return f ? f.name : (anims[k].name === undefined ? anims[k].i : anims[k].name); };
        const A = pick('Walk', 0);
        const B = pick('Run', 1);
        const C = pick('Survey', anims.length > 2 ? 2 : 0);
        check(`${A} cycle w1 + ${B} action w4 start 0.5 fades 0.25/0.3`, { duration: 3, fps: 30, layers: [{ animation: A, mode: 'cycle', weight: 1 }, { animation: B, mode: 'action', weight: 4, start: 0.5, fade_in: 0.25, fade_out: 0.3 }] });
        check(`${A} cycle w0.3 + ${B} cycle w0.4 start 0.2 fade_in 0.5 speed 0.8 (W<1: rest blend)`, { duration: 2.5, fps: 30, layers: [{ animation: A, mode: 'cycle', weight: 0.3 }, { animation: B, mode: 'cycle', weight: 0.4, start: 0.2, fade_in: 0.5, speed: 0.8 }] });
        check(`three layers, ${A} used twice (slerp order)`, { duration: 2, fps: 24, layers: [{ animation: A, mode: 'cycle', weight: 1 }, { animation: C, mode: 'action', weight: 2, start: 0.1, fade_out: 0.2 }, { animation: A, mode: 'action', weight: 0.5, start: 0.05, speed: 2 }] });
        check(`overlapping fades on a short ${B} action`, { duration: 2, fps: 30, layers: [{ animation: A, mode: 'cycle', weight: 1 }, { animation: B, mode: 'action', weight: 1, start: 0.2, fade_in: 5, fade_out: 0.3 }] });
        check(`--literal-start-at: ${A} cycle + ${B} action start 0.6 without fade_in`, { duration: 1.5, fps: 30, layers: [{ animation: A, mode: 'cycle', weight: 1 }, { animation: B, mode: 'action', weight: 1, start: 0.6 }] }, { literalStartAt: true });
      }
    }
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
  process.stdout.write(`${passed} passed, ${failed} failed\n`);
  return failed === 0 ? 0 : 1;
}

// pose(t) of a weight-1 cycle vs pose(t + D), on a fresh mixer each (seek mode).
function periodicityDiff(doc, ref) {
  const scene = buildScene(doc);
  const spec = normalizeSpec({ duration: 0, fps: 30, layers: [{ animation: ref, mode: 'cycle', weight: 1 }] }, 'self-check');
  const prepared = prepare(doc, scene, spec, 'self-check');
  const D = prepared.layers[0].clip.duration;
  const ts = [];
  for (let i = 0; i * 0.037 < D; ++i) ts.push(i * 0.037);
  const a = playSeek(scene, prepared, ts, {});
  const b = playSeek(scene, prepared, ts.map((t) => t + D), {});
  return maxDiff(a, b);
}

// ---------------------------------------------------------------------------------------------------

const USAGE = `usage: node threejs_mix.mjs [--stream] [--literal-start-at] [-v] FILE.gltf|FILE.glb SPEC.json|-
       node threejs_mix.mjs --self-check [FILE.gltf|FILE.glb ...]

Plays SPEC's layers on FILE with three.js's AnimationMixer and prints
{"times": [...], "nodes": {"<node name>": [[x,y,z], ...]}} (world positions) on stdout.
SPEC: {"duration": 3.0, "fps": 30, "layers": [{"animation": "Walk", "mode": "cycle"|"action",
       "weight": 1, "start": 0, "fade_in": 0, "fade_out": 0, "speed": 1}]}
  --stream            one mixer advanced with update(dt) (as an application does) instead of a
                      fresh mixer per sample; the results agree to rounding
  --literal-start-at  play every layer at time 0 with action.startAt(start): three.js then shows a
                      layer without fade_in at its first frame before it starts
  --self-check        compare AnimationMixer with an independent FK/blend computation on a generated
                      file, samples/walker.gltf and shared Fox.glb (or the FILEs given)
Exit codes: 0 ok, 1 bad input data, 2 usage, 3 I/O, 5 internal error.`;

function main(argv) {
  const options = { stream: false, literalStartAt: false };
  const positional = [];
  let selfCheckMode = false;
  for (const a of argv) {
    if (a === '--help' || a === '-h') { process.stdout.write(`${USAGE}\n`); return 0; }
    if (a === '--stream') options.stream = true;
    else if (a === '--literal-start-at') options.literalStartAt = true;
    else if (a === '-v' || a === '--verbose') verbose = true;
    else if (a === '--self-check') selfCheckMode = true;
    else if (a.startsWith('-') && a !== '-') throw new CliError(2, a, 'unknown option (see --help)');
    else positional.push(a);
  }
  if (selfCheckMode) { quiet = true; return selfCheck(positional); }
  if (positional.length !== 2) throw new CliError(2, 'usage', 'expected FILE and SPEC (see --help)');
  const [file, specFile] = positional;
  const spec = loadSpec(specFile);
  const doc = loadDocument(file);
  const { times, nodes } = play(doc, spec, options, specFile);
  process.stdout.write(`${JSON.stringify({ times, nodes })}\n`);
  return 0;
}

// The loader's parts, for the other reference scripts (threejs_retarget.mjs); main runs only when
// this file is the program.
export { CliError, loadDocument, readAccessor, buildScene, readAnimation, buildClip };

const isMain = process.argv[1] !== undefined && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url);
if (isMain) {
  try {
    process.exitCode = main(process.argv.slice(2));
  } catch (e) {
    if (e instanceof CliError) {
      process.stderr.write(`${PROG}: error: ${e.where}: ${String(e.message).replace(/\s*\n\s*/g, ' ')}\n`);
      process.exitCode = e.code;
    } else {
      process.stderr.write(`${PROG}: error: internal: ${e && e.stack ? e.stack : e}\n`);
      process.exitCode = 5;
    }
  }
}
