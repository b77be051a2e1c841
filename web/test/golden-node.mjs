// The golden scenario in the WebAssembly build of the C ABI, under node:
// prints the same lines as `cargo run -p mtr-capi --example golden_poses`.
//   node web/test/golden-node.mjs WASM MTR FRAMES
// Exit status 2 on bad arguments or an unreadable file.
import { readFileSync } from 'node:fs';
import { Mtr } from '../mtr.js';
import { goldenLines } from '../scenario.js';

const [wasmPath, mtrPath, framesArg] = process.argv.slice(2);
const frames = Number(framesArg);
if (!wasmPath || !mtrPath || !Number.isInteger(frames) || frames < 0) {
  console.error('usage: node web/test/golden-node.mjs WASM MTR FRAMES');
  process.exit(2);
}
let wasm, bytes;
try {
  wasm = readFileSync(wasmPath);
  bytes = new Uint8Array(readFileSync(mtrPath));
} catch (e) {
  console.error(`error: ${e.message}`);
  process.exit(2);
}
const mtr = await Mtr.load(wasm);
process.stdout.write(goldenLines(mtr, bytes, frames).join('\n') + '\n');
