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
    contents: `export * from "./rules"; export * from "./pad"; export * from "./qwindow"; export * from "./monitors"; export * from "./control"; export * from "./world"; export { socketUrl } from "./protocol";`,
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

// ---- The rule in control and the decisions between display frames (issue 26, 17, 21) ---------

/** A display frame: t, the displayed decision (rule or -1), the interim goal, extra fields. */
function frame(t, chosen, action, interim = null, extra = {}) {
  return {
    t,
    decision: { chosen, action, status: "", weights: [] },
    interim: interim ?? { kind: "none", heading: 0, point: [0, 0], action: "", set_time: 0, speed: 0 },
    true_pose: [0, 0, 0],
    odometry: [0, 0, 0],
    ...extra,
  };
}
const actions = ["-", "MC", "RLL", "MX", "MC"];

test("in control: the server's field wins; between-frame decisions are listed once", () => {
  const tr = new m.ControlTracker();
  const fd = tr.update(
    frame(1.1, 0, "-", { kind: "point", action: "MX", set_time: 1.02 }, {
      in_control: { rule: 3, action: "MX", since: 1.02 },
      decisions: [
        { time: 1.02, rule: 3, action: "MX", executed: true },
        { time: 1.04, rule: 0, action: "-", executed: true },
        { time: 1.06, rule: 0, action: "-", executed: true },
        { time: 1.1, rule: 0, action: "-", executed: true },
      ],
      decisions_dropped: 2,
    }),
    actions,
    true,
  );
  assert.deepEqual(fd.inControl, { rule: 3, action: "MX", since: 1.02, derived: false });
  assert.equal(fd.entries.length, 4);
  assert.equal(fd.dropped, 2);
  assert.deepEqual(fd.between, [3, 0]); // the last entry is the displayed decision
  assert.equal(fd.shown.time, 1.1);
  assert.equal(fd.entries.filter((e) => e.shown).length, 1);
  // running false (its goal reached): nothing in control
  const done = tr.update(frame(1.15, -1, "-", null, { in_control: { rule: 3, action: "MX", since: 1.02, running: false }, decisions: [] }), actions, true);
  assert.equal(done.inControl, null);
  assert.deepEqual(done.ended, { rule: 3, action: "MX", since: 1.02 });
  // in_control null: nothing in control, even with a goal
  const none = tr.update(frame(1.2, -1, "-", { kind: "point", action: "MX", set_time: 1.02 }, { in_control: null, decisions: [] }), actions, true);
  assert.equal(none.inControl, null);
  assert.equal(none.shown, null);
  assert.deepEqual(none.between, []);
});

test("in control derived (replay): the rule that set the pending interim goal", () => {
  const tr = new m.ControlTracker();
  // the decision that set the goal is displayed: its rule (index 4, the second MC)
  let fd = tr.update(frame(2.0, 4, "MC", { kind: "point", action: "MC", set_time: 2.0 }), actions, null);
  assert.deepEqual(fd.inControl, { rule: 4, action: "MC", since: 2.0, derived: true });
  assert.equal(fd.shown.executed, true); // it set the goal now: executed
  // later frames without a decision: still rule 4, from memory
  fd = tr.update(frame(2.5, -1, "-", { kind: "point", action: "MC", set_time: 2.0 }), actions, null);
  assert.equal(fd.inControl.rule, 4);
  assert.equal(fd.shown, null);
  // the goal reached: nothing in control
  fd = tr.update(frame(3.0, -1, "-"), actions, null);
  assert.equal(fd.inControl, null);
  assert.deepEqual(fd.ended, { rule: 4, action: "MC", since: 2.0 }); // the last rule that was
  // a seek ahead past unseen decisions: the last rule is not known any more
  assert.equal(tr.update(frame(9.0, -1, "-"), actions, null).ended, null);
  // a seek back to a goal set by an unseen decision: the only rule with that action, else unknown
  fd = tr.update(frame(1.0, -1, "-", { kind: "heading", action: "RLL", set_time: 0.8 }), actions, null);
  assert.deepEqual(fd.inControl, { rule: 2, action: "RLL", since: 0.8, derived: true });
  fd = tr.update(frame(1.1, -1, "-", { kind: "point", action: "MC", set_time: 0.9 }), actions, null);
  assert.equal(fd.inControl.rule, -1); // two MC rules: not known which
  assert.equal(fd.inControl.action, "MC");
});

test("the toolbar's decision: none, the wait rule, not executed", () => {
  const live = { paused: false, manual: false, replay: false };
  const tr = new m.ControlTracker();
  assert.match(m.describeDecision(frame(1, -1, "-"), null, live), /^no rule chosen/);
  const wait = tr.update(frame(1, 0, "-"), actions, true);
  assert.equal(m.describeDecision(frame(1, 0, "-"), wait.shown, live), "wait (#0 -) chosen");
  const paused = tr.update(frame(1.1, 3, "MX", null, { decisions: [{ time: 1.1, rule: 3, action: "MX", executed: false }] }), actions, false);
  assert.equal(m.describeDecision(frame(1.1, 3, "MX"), paused.shown, { ...live, paused: true }), "#3 MX chosen, not executed (paused)");
  assert.equal(m.describeDecision(frame(1.2, 3, "MX"), null, { ...live, manual: true }), "#3 MX chosen, not executed (manual)");
  assert.equal(m.describeDecision(frame(1.2, 3, "MX"), null, { paused: false, manual: false, replay: true }), "#3 MX chosen");
  assert.equal(m.decisionLine({ time: 1.1, rule: 3, action: "MX", executed: false, shown: true }), "▶    1.10 #3 MX (not executed)");
  assert.equal(m.decisionLine({ time: 12.34, rule: 0, action: "-", executed: true, shown: false }), "·   12.34 #0 - (wait)");
});

test("collisions: a count going up is a bump; a reset is not", () => {
  assert.equal(m.newCollisions(null, { walls: 3, objects: 0 }), 0);
  assert.equal(m.newCollisions({ walls: 3, objects: 0 }, { walls: 3, objects: 0 }), 0);
  assert.equal(m.newCollisions({ walls: 3, objects: 0 }, { walls: 4, objects: 1 }), 2);
  assert.equal(m.newCollisions({ walls: 3, objects: 1 }, { walls: 0, objects: 0 }), 0);
  assert.equal(m.newCollisions({ walls: 3, objects: 1 }, undefined), 0);
});

test("world view: the scene's extent, fitted with y up", () => {
  const w = { width: 4, height: 3, walls: [[0, 0, 4, 0], [4, 0, 4, 3]], objects: [{ kind: "can", x: 5, y: 1, phi: 0, radius: 0.5, colour: "#ff0000" }], start: [1, 1, 0] };
  assert.deepEqual(m.worldBounds(w), [0, 0, 5.5, 3]);
  assert.deepEqual(m.worldBounds({ width: 2, height: 1, walls: [], objects: [] }), [0, 0, 2, 1]);
  const v = m.fitView(0, 0, 4, 2, 420, 420, 10);
  assert.equal(v.scale, 100);
  assert.equal(v.x(0), 10);
  assert.equal(v.x(4), 410);
  assert.equal(v.y(0), 310); // y up: the bottom edge lower on the canvas
  assert.equal(v.y(2), 110);
});

test("the WebSocket URL passes the page's token on", () => {
  assert.equal(m.socketUrl({ protocol: "http:", host: "h:8765", search: "" }), "ws://h:8765/");
  assert.equal(m.socketUrl({ protocol: "http:", host: "h:8765", search: "?token=abc" }), "ws://h:8765/?token=abc");
  assert.equal(m.socketUrl({ protocol: "https:", host: "h", search: "?x=1&token=a%20b%26c" }), "wss://h/?token=a%20b%26c");
  assert.equal(m.socketUrl({ protocol: "file:", host: "", search: "" }), "ws://127.0.0.1:8765/");
});

console.log(`unit: all ${n} tests passed`);
