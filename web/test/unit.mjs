#!/usr/bin/env node
// Unit tests of the page's pure functions (no browser, no server): node test/unit.mjs
// The TypeScript modules are bundled in memory with esbuild and imported from a data: URL.
import { build } from "esbuild";
import assert from "node:assert/strict";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const src = join(dirname(fileURLToPath(import.meta.url)), "..", "src");
const out = await build({
  stdin: {
    contents: `export * from "./rules"; export * from "./pad"; export * from "./qwindow"; export * from "./monitors";`,
    resolveDir: src,
    loader: "ts",
  },
  bundle: true,
  format: "esm",
  platform: "neutral",
  write: false,
  logLevel: "error",
});
const m = await import(`data:text/javascript;base64,${Buffer.from(out.outputFiles[0].text).toString("base64")}`);

let n = 0;
function test(name, f) {
  f();
  ++n;
  console.log(`ok   ${name}`);
}

test("weight function: constant beyond the ends, linear between", () => {
  const w = "=AOI_AHEAD_VISITS:20@0,2@12";
  assert.equal(m.evalWeightFunction(w, -5), 20);
  assert.equal(m.evalWeightFunction(w, 0), 20);
  assert.equal(m.evalWeightFunction(w, 6), 11);
  assert.equal(m.evalWeightFunction(w, 12), 2);
  assert.equal(m.evalWeightFunction(w, 100), 2);
  assert.equal(m.evalWeightFunction(w, null), null);
  assert.equal(m.evalWeightFunction("5", 1), null);
  assert.equal(m.weightScalarName(w), "AOI_AHEAD_VISITS");
  assert.equal(m.evalWeightFunction("=ACCESS_AHEAD:0@300,10@1000", 650), 5);
});

test("pad: up is forward, right is clockwise, distance is speed", () => {
  const up = m.padCommand(0, 100, 100);
  assert.equal(up.v, m.V_MAX);
  assert.equal(up.omega, 0);
  const half = m.padCommand(0, 50, 100);
  assert.equal(half.v, m.V_MAX / 2);
  const right = m.padCommand(100, 0, 100);
  assert.equal(right.omega, -m.OMEGA_MAX);
  const left = m.padCommand(-100, 0, 100);
  assert.equal(left.omega, m.OMEGA_MAX);
  const diag = m.padCommand(50, 50, 100);
  assert.ok(Math.abs(diag.omega + m.OMEGA_MAX / 2) < 1e-3);
  assert.ok(diag.v > 0 && diag.v < m.V_MAX);
});

test("Q-table: the server's shape, absent table", () => {
  assert.equal(m.parseQTable(null), null);
  const q = m.parseQTable({
    file: "q.q",
    rings: 12,
    horizon: 1.5,
    states: [
      { index: 0, ring: 0, sector: 0, x: 0.05, y: -0.07, value: -1.2, next: null, outcome: "reached" },
      { index: 1, ring: 1, sector: 0, x: 0.2, y: 0.1, value: -2, next: 0, outcome: "continue" },
    ],
  });
  assert.equal(q.states.length, 2);
  assert.equal(q.states[1].next, 0);
  assert.equal(q.states[0].outcome, "reached");
  assert.equal(q.canSave, false);
  assert.equal(q.rings.length, 3); // two ring centres and the horizon
});

test("scalars are formatted compactly", () => {
  assert.equal(m.formatScalar(3), "3");
  assert.equal(m.formatScalar(123.456), "123");
  assert.equal(m.formatScalar(2.345), "2.35");
  assert.equal(m.formatScalar(0.0456), "0.046");
});

console.log(`unit: all ${n} tests passed`);
