// A stand-in for `mbl console` for page development (not used by the tests): serves dist/ and
// speaks the console's Foxglove WebSocket protocol with synthetic frames at 10 Hz.
//   node test/mock-server.mjs [--port 8765]
import { createServer } from "node:http";
import { readFileSync, existsSync } from "node:fs";
import { join, dirname, extname } from "node:path";
import { fileURLToPath } from "node:url";
import { WebSocketServer } from "ws";

const dist = join(dirname(fileURLToPath(import.meta.url)), "..", "dist");
const port = Number(process.argv[process.argv.indexOf("--port") + 1]) || 8765;
const types = { ".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".map": "application/json" };
const http = createServer((req, res) => {
  const p = join(dist, req.url === "/" ? "index.html" : req.url.split("?")[0]);
  if (!existsSync(p)) return res.writeHead(404).end();
  res.writeHead(200, { "content-type": types[extname(p)] ?? "application/octet-stream" }).end(readFileSync(p));
});
const wss = new WebSocketServer({ server: http, handleProtocols: (p) => (p.has("foxglove.websocket.v1") ? "foxglove.websocket.v1" : false) });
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
  ],
  actions: [{ name: "MC" }, { name: "RLL" }, { name: "CC" }], echo: ["mock server"], frame_count: 0, qtable: null, wall_time_ms: 0,
};
{ // a synthetic Q-table: 12 rings x 15 sectors over 240 degrees, value = -time to the centre
  const edges = Array.from({ length: 13 }, (_, i) => 0.06 + 1.44 * ((i + 1.5 * i * i / 12) / (12 + 1.5 * 12)));
  const states = [];
  for (let r = 0; r < 12; r++) for (let k = 0; k < 15; k++) {
    const rad = (edges[r] + edges[r + 1]) / 2, a = ((k + 0.5) / 15 - 0.5) * (240 * Math.PI / 180);
    states.push({ x: rad * Math.cos(a), y: rad * Math.sin(a), value: -(rad / 0.6 + Math.abs(a) / 5), next: r > 0 ? (r - 1) * 15 + Math.round(k + (7 - k) * 0.3) : null });
  }
  state.qtable = { file: "mock.q", ring_edges: edges, states, can_save: true };
}
let t = 0, n = 0, x = 0, y = 0, th = 0, drive = { v: 0, omega: 0 };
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
    else if (cmd.cmd === "drive") drive = cmd;
    else if (cmd.cmd === "rule_add") { const [a, l, w] = cmd.text.slice(1).split(/\s+/); state.rules.push({ index: state.rules.length, action: a, level: Number(l), weight: w.replace(";", ""), text: cmd.text, comment: "", support: cmd.support }); state.unsaved = true; }
    state.echo = [...state.echo.slice(-50), `> ${JSON.stringify(cmd)}`];
    for (const k of clients) k.send("/console", { ...state, wall_time_ms: Date.now() });
  });
  ws.on("close", () => clients.delete(c));
});
setInterval(() => {
  t += 0.1; n++;
  if (!state.frozen) { th += drive.omega * 0.1; x += drive.v * 0.1 * Math.cos(th); y += drive.v * 0.1 * Math.sin(th); }
  const bools = monitors.filter((m) => m.kind === "bool").map((_, i) => ((n >> i) & 1 ? "1" : "0")).join("");
  const frame = { frame: n, t, true_pose: [x, y, th], odometry: [x, y, th], psd: [], camera_pan: 0.3 * Math.sin(t), ticks: [0, 0], camera: null, interest: n % 40 < 20,
    goal: { visible: true, side: "ahead", bearing: 0.4, width: 0.1, pixels: 300, distance: n % 20 < 10 ? 1.2 : null, time: t }, bools, scalars: [n % 15],
    decision: { draw: 0.3, chosen: 1, action: "MC", level: 50, competing: 2, total_weight: 10, status: "nCc", weights: [[1, 6, 0.6], [2, 4, 0.4]] },
    interim: { kind: n % 30 < 15 ? "point" : "heading", heading: th + 0.5, point: [x + 0.8, y + 0.3], action: "MC", set_time: t, speed: 1 },
    command: drive, status: "running", reason: "none" };
  const ang = (i) => (i * Math.PI) / 180;
  const ranges = Array.from({ length: 360 }, (_, i) => 1 + 0.5 * Math.abs(Math.sin(ang(i) * 2 + t * 0.1)));
  const map = { frame: n, start_angle: 0, end_angle: ang(359), ranges, intensities: ranges.map((_, i) => (i % 3) + 1),
    age_mm: ranges.map(() => 100), accessible_mm: ranges.map((r) => Math.round(r * 800)), interest_mm: ranges.map((r, i) => (i > 20 && i < 40 ? Math.round(r * 800) : 0)),
    unknown: ranges.map((_, i) => (i > 100 && i < 140 ? "1" : "0")).join("") };
  const px = Buffer.alloc(160 * 120 * 3); for (let i = 0; i < px.length; i++) px[i] = (i * 7 + n) & 255;
  for (const c of clients) {
    c.send("/frame", { wall_time_ms: Date.now(), ...frame });
    c.send("/map", map);
    if (n % 3 === 0) c.send("/camera", { width: 160, height: 120, encoding: "rgb8", step: 480, data: px.toString("base64") });
  }
}, 100);
http.listen(port, "127.0.0.1", () => console.log(`mock console on http://127.0.0.1:${port}/`));
