// A stand-in for `mbl console` for page development (not used by the tests): serves dist/ and
// speaks the console's Foxglove WebSocket protocol with synthetic frames at 10 Hz from 50 Hz
// ticks: decisions between frames (`decisions`), the rule `in_control`, `collisions` (drive into
// the walls in manual mode) and the scene (`world` in the state), as docs/console.md says.
//   node test/mock-server.mjs [--port 8765] [--token T (WebSockets need ?token=T)]
//                             [--replay (as a recording: no world, none of the live frame fields)]
import { createServer } from "node:http";
import { readFileSync, existsSync } from "node:fs";
import { join, dirname, extname } from "node:path";
import { fileURLToPath } from "node:url";
import { WebSocketServer } from "ws";

const dist = join(dirname(fileURLToPath(import.meta.url)), "..", "dist");
const argv = process.argv;
const port = Number(argv[argv.indexOf("--port") + 1]) || 8765;
const token = argv.includes("--token") ? argv[argv.indexOf("--token") + 1] : null;
const replay = argv.includes("--replay");
const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".map": "application/json" };
const http = createServer((req, res) => {
  const path = req.url.split("?")[0];
  const p = join(dist, path === "/" ? "index.html" : path);
  if (!existsSync(p) || !extname(p)) return res.writeHead(404).end();
  res.writeHead(200, { "content-type": types[extname(p)] ?? "application/octet-stream" }).end(readFileSync(p));
});
const wss = new WebSocketServer({
  server: http,
  handleProtocols: (p) => (p.has("foxglove.websocket.v1") ? "foxglove.websocket.v1" : false),
  verifyClient: ({ req }) => token === null || new URL(req.url, "http://x").searchParams.get("token") === token,
});
const monitors = ["STALE_VIEW", "PURSUING", "CAM_AHEAD", "UNKNOWN_LEFT", "UNKNOWN_RIGHT", "GOAL_KNOWN", "GOAL_PATH", "AOI_AHEAD"]
  .map((name, slot) => ({ name, kind: "bool", slot, unit: "", description: name.toLowerCase() }))
  .concat([{ name: "AOI_AHEAD_VISITS", kind: "scalar", slot: 0, unit: "s", description: "visits" }]);
const state = {
  mode: "live", manual: false, paused: false, frozen: false, recording: false, recorded_frames: 0, unsaved: false,
  rules_file: "tables/navigation.mbt", monitors,
  rules: [
    { index: 0, action: "-", level: 150, weight: "1", text: "- 150 1 STALE_VIEW !PURSUING ; wait", comment: "wait", support: [{ name: "STALE_VIEW", value: true }, { name: "PURSUING", value: false }] },
    { index: 1, action: "MC", level: 50, weight: "=AOI_AHEAD_VISITS:20@0,2@12", text: "MC 50 =AOI_AHEAD_VISITS:20@0,2@12 AOI_AHEAD", comment: "opening", support: [{ name: "AOI_AHEAD", value: true }] },
    { index: 2, action: "RLL", level: 50, weight: "4", text: "RLL 50 4 AOI_AHEAD", comment: "turn", support: [{ name: "AOI_AHEAD", value: true }] },
    // filler up to rule 39 MX, below the fold of the rule list (issue 26, 18)
    ...Array.from({ length: 39 }, (_, k) => {
      const index = k + 3, action = index === 39 ? "MX" : ["SC", "CC", "RL", "RR", "MR"][k % 5], level = 40 - (k % 7);
      return { index, action, level, weight: "2", text: `${action} ${level} 2 UNKNOWN_LEFT ; filler ${index}`, comment: `filler ${index}`, support: [{ name: "UNKNOWN_LEFT", value: index % 2 === 0 }] };
    }),
  ],
  actions: [{ name: "MC" }, { name: "RLL" }, { name: "CC" }, { name: "MX" }], echo: ["mock server"], frame_count: 0, qtable: null, wall_time_ms: 0,
  // the static scene: a 4 x 3 m room with an inner wall, the red can and a box
  world: { width: 4, height: 3, walls: [[0, 0, 4, 0], [4, 0, 4, 3], [4, 3, 0, 3], [0, 3, 0, 0], [2.5, 0, 2.5, 1.8]],
    objects: [{ kind: "can", x: 3.3, y: 0.6, phi: 0, radius: 0.033, colour: "#dc1414" }, { kind: "box", x: 1.2, y: 2.3, phi: 0.4, radius: 0.1, colour: "#c8a050" }],
    start: [1, 1.5, 0] },
};
if (replay) Object.assign(state, { mode: "replay", world: null, frame_count: 5000 });
{ // a synthetic Q-table: 12 rings x 15 sectors over 240 degrees, value = -time to the centre
  const edges = Array.from({ length: 13 }, (_, i) => 0.06 + 1.44 * ((i + 1.5 * i * i / 12) / (12 + 1.5 * 12)));
  const states = [];
  for (let r = 0; r < 12; r++) for (let k = 0; k < 15; k++) {
    const rad = (edges[r] + edges[r + 1]) / 2, a = ((k + 0.5) / 15 - 0.5) * (240 * Math.PI / 180);
    states.push({ x: rad * Math.cos(a), y: rad * Math.sin(a), value: -(rad / 0.6 + Math.abs(a) / 5), next: r > 0 ? (r - 1) * 15 + Math.round(k + (7 - k) * 0.3) : null });
  }
  state.qtable = { file: "mock.q", ring_edges: edges, states, can_save: true };
}
const TICK = 0.02, TICKS_PER_FRAME = 5, ROBOT_R = 0.09;
let t = 0, n = 0, tick = 0, x = 1, y = 1.5, th = 0, odo = [1, 1.5, 0], drive = { v: 0, omega: 0 };
let pursuit = null; // {rule, action, since, until}: the interim goal of the rule in control
let stale = 0, stepOnce = false, touching = false;
let collisions = { walls: 0, objects: 0 }, decisions = [], dropped = 0, lastDecision = null;
const chooseable = [1, 2, 39]; // the rules the mock chooses in turn (the wait rule between)
function resetRun() { t = 0; n = 0; tick = 0; x = 1; y = 1.5; th = 0; odo = [1, 1.5, 0]; pursuit = null; stale = 0; collisions = { walls: 0, objects: 0 }; decisions = []; dropped = 0; }
const clients = new Set();
wss.on("connection", (ws) => {
  const subs = new Map();
  ws.send(JSON.stringify({ op: "serverInfo", name: "mock", capabilities: ["clientPublish", "time"], supportedEncodings: ["json"], metadata: { mode: "live" }, sessionId: "1" }));
  const topics = ["/frame", "/map", "/camera", "/edges", "/console"];
  ws.send(JSON.stringify({ op: "advertise", channels: topics.map((topic, i) => ({ id: i + 1, topic, encoding: "json", schemaName: "x", schemaEncoding: "jsonschema", schema: "{}" })) }));
  const c = { ws, subs, send(topic, obj) { for (const [id, ch] of subs) if (topics[ch - 1] === topic) { const p = Buffer.from(JSON.stringify(obj)); const b = Buffer.alloc(13); b[0] = 1; b.writeUInt32LE(id, 1); b.writeBigUInt64LE(BigInt(Math.round(t * 1e9)), 5); ws.send(Buffer.concat([b, p])); } } };
  clients.add(c);
  ws.on("message", (data, isBinary) => {
    if (!isBinary) {
      const m = JSON.parse(data.toString());
      if (m.op === "subscribe") for (const s of m.subscriptions) { subs.set(s.id, s.channelId); if (topics[s.channelId - 1] === "/console") c.send("/console", { ...state, wall_time_ms: Date.now() }); }
      return;
    }
    const cmd = JSON.parse(data.subarray(5).toString());
    if (cmd.cmd === "manual") state.manual = cmd.on;
    else if (cmd.cmd === "pause") state.paused = cmd.on;
    else if (cmd.cmd === "freeze") state.frozen = cmd.on;
    else if (cmd.cmd === "drive") { drive = cmd; state.drive = { v: cmd.v, omega: cmd.omega }; }
    else if (cmd.cmd === "step") stepOnce = true;
    else if (cmd.cmd === "reset") resetRun();
    else if (cmd.cmd === "rule_add") { const [a, l, w] = cmd.text.slice(1).split(/\s+/); state.rules.push({ index: state.rules.length, action: a, level: Number(l), weight: w.replace(";", ""), text: cmd.text, comment: "", support: cmd.support }); state.unsaved = true; }
    state.echo = [...state.echo.slice(-50), `> ${JSON.stringify(cmd)}`, ...(cmd.cmd === "drive" ? [`drive v=${cmd.v} omega=${cmd.omega}`] : [])];
    for (const k of clients) k.send("/console", { ...state, wall_time_ms: Date.now() });
  });
  ws.on("close", () => clients.delete(c));
});
/** One 20 ms tick: motion, a collision when the robot starts touching a wall, the decision. */
function tickOnce() {
  t += TICK; tick++;
  const v = state.manual ? drive.v : pursuit ? 0.2 : 0, omega = state.manual ? drive.omega : pursuit ? 0.6 * Math.sin(t) : 0;
  th += omega * TICK; x += v * TICK * Math.cos(th); y += v * TICK * Math.sin(th);
  odo = [odo[0] + v * TICK * Math.cos(odo[2]) * 1.02, odo[1] + v * TICK * Math.sin(odo[2]) * 1.02, odo[2] + omega * TICK * 0.98];
  const cx = Math.min(4 - ROBOT_R, Math.max(ROBOT_R, x)), cy = Math.min(3 - ROBOT_R, Math.max(ROBOT_R, y));
  const touch = cx !== x || cy !== y;
  if (touch && !touching) collisions = { ...collisions, walls: collisions.walls + 1 };
  touching = touch; x = cx; y = cy;
  if (pursuit && t >= pursuit.until) pursuit = null; // the interim goal is reached
  const executing = (!state.paused || stepOnce) && !state.manual;
  let rule = -1;
  if (!pursuit) {
    // while not pursuing: the wait rule for a few ticks (a fresh camera frame), then a real rule
    rule = stale++ % 7 < 4 ? 0 : chooseable[Math.floor(t * 3) % chooseable.length];
    if (executing) stepOnce = false;
    if (executing && rule !== 0) { pursuit = { rule, action: state.rules[rule].action, since: t, until: t + 0.6 + (rule % 3) * 0.5 }; stale = 0; }
    decisions.push({ time: t, rule, action: state.rules[rule].action, executed: executing });
    if (decisions.length > 64) { dropped += decisions.length - 64; decisions = decisions.slice(-64); }
  }
  lastDecision = rule;
}
setInterval(() => {
  if (state.frozen) return;
  for (let k = 0; k < TICKS_PER_FRAME; k++) tickOnce();
  n++;
  const bools = monitors.filter((m) => m.kind === "bool").map((_, i) => ((n >> i) & 1 ? "1" : "0")).join("");
  const chosen = lastDecision, nr = state.rules.length;
  const status = Array.from({ length: nr }, (_, i) => (i === chosen ? "C" : chooseable.includes(i) || i === 0 ? (chosen >= 0 ? "c" : "a") : i % 4 === 0 ? "a" : "n")).join("");
  const weights = [...status].flatMap((c, i) => (c === "n" ? [] : [[i, 2, c === "C" ? 0.5 : c === "c" ? 0.25 : 0]]));
  const frame = { frame: n, t, true_pose: [x, y, th], odometry: odo, objects: (state.world?.objects ?? []).map((o) => [o.x, o.y, o.phi]), psd: [], camera_pan: 0.3 * Math.sin(t), ticks: [0, 0], camera: null, interest: n % 40 < 20,
    goal: { visible: true, side: "ahead", bearing: 0.4, width: 0.1, pixels: 300, distance: n % 20 < 10 ? 1.2 : null, time: t }, bools, scalars: [n % 15],
    decision: { draw: 0.3, chosen, action: chosen >= 0 ? state.rules[chosen].action : "-", level: chosen >= 0 ? state.rules[chosen].level : null, competing: 3, total_weight: 8, status, weights },
    interim: pursuit ? { kind: pursuit.rule === 2 ? "heading" : "point", heading: odo[2] + 0.5, point: [odo[0] + 0.8, odo[1] + 0.3], action: pursuit.action, set_time: pursuit.since, speed: 1 }
      : { kind: "none", heading: 0, point: [0, 0], action: "", set_time: 0, speed: 0 },
    command: drive, status: "running", reason: "none",
    in_control: pursuit ? { rule: pursuit.rule, action: pursuit.action, since: pursuit.since, running: true } : null,
    decisions, decisions_dropped: dropped, collisions };
  decisions = []; dropped = 0;
  if (replay) for (const k of ["in_control", "decisions", "decisions_dropped", "collisions"]) delete frame[k];
  const ang = (i) => (i * Math.PI) / 180;
  const ranges = Array.from({ length: 360 }, (_, i) => 1 + 0.5 * Math.abs(Math.sin(ang(i) * 2 + t * 0.1)));
  const map = { frame: n, start_angle: 0, end_angle: ang(359), ranges, intensities: ranges.map((_, i) => (i % 3) + 1),
    age_mm: ranges.map(() => 100), accessible_mm: ranges.map((r) => Math.round(r * 800)), interest_mm: ranges.map((r, i) => (i > 20 && i < 40 ? Math.round(r * 800) : 0)),
    unknown: ranges.map((_, i) => (i > 100 && i < 140 ? "1" : "0")).join("") };
  const px = Buffer.alloc(160 * 120 * 3); for (let i = 0; i < px.length; i++) px[i] = (i * 7 + n) & 255;
  const edges = Buffer.alloc(160 * 120); for (let i = 0; i < edges.length; i++) edges[i] = (i + n) % 23 === 0 ? 255 : 0;
  for (const c of clients) {
    c.send("/frame", replay ? frame : { wall_time_ms: Date.now(), ...frame });
    c.send("/map", map);
    if (n % 3 === 0) c.send("/camera", { width: 160, height: 120, encoding: "rgb8", step: 480, data: px.toString("base64") });
    if (n % 3 === 0) c.send("/edges", { width: 160, height: 120, encoding: "mono8", step: 160, data: edges.toString("base64") });
  }
}, 100);
http.listen(port, "127.0.0.1", () => console.log(`mock console on http://127.0.0.1:${port}/`));
