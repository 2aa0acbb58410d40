#!/usr/bin/env node
// threejs_players.mjs: the joint rotations three.js plays from a GLB's LINEAR rotation channels, for
// tests/cli/player_agreement_test.cpp (keys added for players that lerp quaternion components must not
// change what a slerping player shows).
//
//   node threejs_players.mjs [--samples N] FILE.glb
//
// stdout: {"animations": [{"name", "duration", "times": [t0, ...],
//                          "channels": [{"node": index, "rotations": [[x, y, z, w] at t0, ...]}]}]}
//
// Each rotation channel becomes a THREE.QuaternionKeyframeTrack with InterpolateLinear, as
// GLTFLoader makes it; the value at t is that track's own interpolant (QuaternionLinearInterpolant,
// i.e. Quaternion.slerpFlat on the shortest path between the keys around t), which is what an
// AnimationMixer playing the clip alone at weight 1 writes to the node (PropertyMixer with one
// contribution of weight 1: no blending). Times: N + 1 instants k * duration / N, duration being
// three's AnimationClip duration (the last key time of the clip). Only what the tools write is read:
// GLB, float accessors without sparse or stride; anything else is refused (exit 4). Errors: one
// line "threejs_players: error: WHERE: message"; exit 1 bad input, 2 usage, 3 I/O, 4 unsupported.
import fs from 'node:fs';
import process from 'node:process';
import * as THREE from 'three';

const PROG = 'threejs_players';
class CliError extends Error {
  constructor(code, where, message) {
    super(message);
    this.code = code;
    this.where = where;
  }
}

function readGlb(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    throw new CliError(3, file, e.message);
  }
  if (bytes.length < 20 || bytes.readUInt32LE(0) !== 0x46546c67) throw new CliError(4, file, 'not a GLB');
  let offset = 12;
  let json = null;
  let bin = null;
  while (offset + 8 <= bytes.length) {
    const length = bytes.readUInt32LE(offset);
    const type = bytes.readUInt32LE(offset + 4);
    const data = bytes.subarray(offset + 8, offset + 8 + length);
    if (type === 0x4e4f534a) json = JSON.parse(data.toString('utf8'));
    else if (type === 0x004e4942) bin = data;
    offset += 8 + length;
  }
  if (!json) throw new CliError(1, file, 'GLB without a JSON chunk');
  return { file, json, bin };
}

// A float accessor as a Float32Array (three's KeyframeTrack stores Float32Arrays too).
function floats(doc, index) {
  const where = `${doc.file}: /accessors/${index}`;
  const acc = doc.json.accessors[index];
  const size = { SCALAR: 1, VEC4: 4 }[acc.type];
  if (acc.componentType !== 5126 || !size || acc.sparse) throw new CliError(4, where, 'not a plain float SCALAR/VEC4');
  const view = doc.json.bufferViews[acc.bufferView];
  if (view.buffer !== 0 || !doc.bin || (view.byteStride && view.byteStride !== 4 * size)) {
    throw new CliError(4, where, 'only tightly packed data in the GLB BIN chunk is read');
  }
  const start = (view.byteOffset || 0) + (acc.byteOffset || 0);
  const out = new Float32Array(acc.count * size);
  for (let i = 0; i < out.length; ++i) out[i] = doc.bin.readFloatLE(start + 4 * i);
  return out;
}

function play(doc, samples) {
  return (doc.json.animations || []).map((anim) => {
    const channels = [];
    for (const ch of anim.channels) {
      const sampler = anim.samplers[ch.sampler];
      if (ch.target.path !== 'rotation' || ch.target.node === undefined) continue;
      if ((sampler.interpolation || 'LINEAR') !== 'LINEAR') continue;
      const track = new THREE.QuaternionKeyframeTrack(`n${ch.target.node}.quaternion`, floats(doc, sampler.input),
        floats(doc, sampler.output), THREE.InterpolateLinear);
      channels.push({ node: ch.target.node, track });
    }
    const clip = new THREE.AnimationClip(anim.name || '', -1, channels.map((c) => c.track));
    const times = [];
    for (let k = 0; k <= samples; ++k) times.push((clip.duration * k) / samples);
    return {
      name: anim.name || '',
      duration: clip.duration,
      times,
      channels: channels.map(({ node, track }) => {
        const interpolant = track.createInterpolant(new Float32Array(4));
        return { node, rotations: times.map((t) => Array.from(interpolant.evaluate(t))) };
      }),
    };
  });
}

function main(argv) {
  let samples = 997;  // prime: instants fall between keys at every key spacing
  const files = [];
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--samples') samples = Number(argv[++i]);
    else if (argv[i].startsWith('-')) throw new CliError(2, argv[i], 'unknown option');
    else files.push(argv[i]);
  }
  if (files.length !== 1 || !(samples >= 1 && samples <= 1e6)) throw new CliError(2, 'usage', 'expected [--samples 1..1e6] FILE.glb');
  process.stdout.write(`${JSON.stringify({ animations: play(readGlb(files[0]), Math.floor(samples)) })}\n`);
  return 0;
}

try {
  process.exitCode = main(process.argv.slice(2));
} catch (e) {
  const code = e instanceof CliError ? e.code : 5;
  process.stderr.write(`${PROG}: error: ${e.where || 'internal'}: ${e.message}\n`);
  process.exitCode = code;
}
