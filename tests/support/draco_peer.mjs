// A peer decode of a surface glb for the browser tests, independent of the viewer's glb worker
// (web/js/glb_worker.js runs three.js's wasm Draco decoder): the glb container read here with
// Buffer, the KHR_draco_mesh_compression bitstream of its first primitive written to a .drc and
// decoded by Debian's native `draco_decoder` (libdraco 1.5.5, the `draco` package) into a binary
// PLY, which is read back: positions, normals and triangles in the decoded vertex order.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

export const dracoDecoderCli = () => {
  const r = spawnSync('draco_decoder', ['--help'], { encoding: 'utf8' });
  return r.error ? null : 'draco_decoder';
};

// {json, jsonLength, jsonText, bin} of a glb file's bytes.
export function readGlb(bytes) {
  if (bytes.toString('latin1', 0, 4) !== 'glTF') throw new Error('not a glb');
  const jsonLength = bytes.readUInt32LE(12);
  const jsonText = bytes.toString('utf8', 20, 20 + jsonLength);
  const binStart = 20 + jsonLength + 8;
  const bin = bytes.subarray(binStart, binStart + bytes.readUInt32LE(20 + jsonLength));
  return { json: JSON.parse(jsonText), jsonLength, jsonText, bin };
}

// A glb of `json` and `bin` (Buffers padded as the spec asks: JSON with spaces, BIN with zeros).
export function writeGlb(json, bin) {
  let text = Buffer.from(JSON.stringify(json));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const body = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  const header = Buffer.alloc(20);
  header.writeUInt32LE(0x46546c67, 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(12 + 8 + text.length + 8 + body.length, 8);
  header.writeUInt32LE(text.length, 12);
  header.writeUInt32LE(0x4e4f534a, 16);
  const binHeader = Buffer.alloc(8);
  binHeader.writeUInt32LE(body.length, 0);
  binHeader.writeUInt32LE(0x004e4942, 4);
  return Buffer.concat([header, text, binHeader, body]);
}

// The first primitive of `glbFile` decoded by draco_decoder: {positions, normals, indices}
// (Float32Array, Float32Array | null, Uint32Array).  `dir`: where the .drc and .ply go.
export function decodeWithDracoCli(glbFile, dir) {
  const { json, bin } = readGlb(fs.readFileSync(glbFile));
  const ext = json.meshes[0].primitives[0].extensions?.KHR_draco_mesh_compression;
  if (!ext) throw new Error(`${glbFile}: the first primitive is not Draco compressed`);
  const bv = json.bufferViews[ext.bufferView];
  const base = path.join(dir, path.basename(glbFile, '.glb'));
  fs.writeFileSync(`${base}.drc`, bin.subarray(bv.byteOffset ?? 0, (bv.byteOffset ?? 0) + bv.byteLength));
  const r = spawnSync('draco_decoder', ['-i', `${base}.drc`, '-o', `${base}.peer.ply`], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`draco_decoder failed: ${r.stderr || r.stdout}`);
  return readPly(fs.readFileSync(`${base}.peer.ply`));
}

// draco_decoder's binary PLY: float x y z [nx ny nz] per vertex, uchar-counted int lists per face.
function readPly(bytes) {
  const end = bytes.indexOf('end_header\n');
  const header = bytes.toString('latin1', 0, end);
  const vertices = Number(header.match(/element vertex (\d+)/)[1]);
  const faces = Number(header.match(/element face (\d+)/)[1]);
  const props = [...header.matchAll(/property float (\w+)/g)].map((m) => m[1]);
  if (!/property list uchar int vertex_indices/.test(header)) throw new Error('unexpected PLY face list');
  let at = end + 'end_header\n'.length;
  const positions = new Float32Array(3 * vertices);
  const normals = props.includes('nx') ? new Float32Array(3 * vertices) : null;
  for (let v = 0; v < vertices; ++v) {
    for (const [k, name] of props.entries()) {
      const x = bytes.readFloatLE(at + 4 * k);
      const c = 'xyz'.indexOf(name.at(-1));
      if (name.length === 1) positions[3 * v + c] = x;
      else if (normals && name.startsWith('n')) normals[3 * v + c] = x;
    }
    at += 4 * props.length;
  }
  const indices = new Uint32Array(3 * faces);
  for (let f = 0; f < faces; ++f) {
    if (bytes[at] !== 3) throw new Error(`face ${f} has ${bytes[at]} corners`);
    for (let c = 0; c < 3; ++c) indices[3 * f + c] = bytes.readInt32LE(at + 1 + 4 * c);
    at += 13;
  }
  return { positions, normals, indices };
}
