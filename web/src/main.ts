// The console page: connects to the server's Foxglove WebSocket (same host and port), shows
// the frames and the console state, and sends commands on /command (docs/console.md).
import { ControlTracker, describeDecision, newCollisions, type FrameDecisions } from "./control";
import { DecisionLog } from "./decisionlog";
import { byId } from "./dom";
import { Graphs } from "./graphs";
import { SpatialMap } from "./map";
import { MonitorPanel } from "./monitors";
import { Pad } from "./pad";
import { FoxgloveConnection, socketUrl } from "./protocol";
import { drawQ, parseQTable } from "./qwindow";
import { setRobot } from "./robot";
import { RuleTable } from "./rules";
import { LatencyStats } from "./stats";
import type { Command, ConsoleState, Frame, MapMsg, RawImage, Timeline } from "./types";
import { drawGoalView, drawRawImage } from "./views";
import { WorldView } from "./world";

const TOPICS = ["/frame", "/map", "/camera", "/edges", "/console", "/timeline"];

let state: ConsoleState | null = null;
let frame: Frame | null = null;
let map: MapMsg | null = null;
let pendingFrame: Frame | null = null;
let pendingMap: MapMsg | null = null;
let pendingCamera: RawImage | null = null;
let pendingEdges: RawImage | null = null;
let stateDirty = false;
let lastDrawnMap: MapMsg | null = null;
const stats = new LatencyStats();
const tracker = new ControlTracker();
let lastDecisions: FrameDecisions | null = null;
let collisions: { walls: number; objects: number } | null = null;
let stateDirtyWorld = true; // the world view needs drawing without a new frame (shown, new world)

const spatial = new SpatialMap(byId<HTMLCanvasElement>("map"));
const monitors = new MonitorPanel(byId("monitors"), byId("scalars"));
const rules = new RuleTable(
  byId("rules"),
  (index, delta) => send({ cmd: "rule_move", index, delta }),
  (name) => monitors.scalarValue(frame, name),
  (name) => monitors.state(frame, name),
);
const graphs = new Graphs(
  byId<HTMLCanvasElement>("graphs"),
  (f) => send({ cmd: "seek", frame: f }),
  () => state?.mode === "replay",
);
const world = new WorldView(byId<HTMLCanvasElement>("world"));
const decisionLog = new DecisionLog(byId("decisions"));
const pad = new Pad(byId<HTMLCanvasElement>("pad"), () => Boolean(state?.manual), (v, omega) => send({ cmd: "drive", v, omega }));

const conn = new FoxgloveConnection(socketUrl(location), TOPICS, {
  onOpen: () => setConn(true),
  onClose: () => setConn(false),
  onStatus: (level, message) => status(`server: ${message}`, level >= 2),
  onMessage: (topic, payload) => {
    switch (topic) {
      case "/frame":
        pendingFrame = payload as Frame;
        break;
      case "/map":
        pendingMap = payload as MapMsg;
        break;
      case "/camera":
        pendingCamera = payload as RawImage;
        break;
      case "/edges":
        pendingEdges = payload as RawImage;
        break;
      case "/console":
        state = payload as ConsoleState;
        setRobot((payload as { robot?: unknown }).robot);
        stateDirty = true;
        break;
      case "/timeline":
        graphs.setTimeline(payload as Timeline);
        break;
      default:
        break;
    }
  },
});
conn.connect();

function send(cmd: Command): void {
  if (!conn.publish(cmd)) status("not connected", true);
}

function setConn(on: boolean): void {
  const c = byId("conn");
  c.textContent = on ? "connected" : "disconnected";
  c.classList.toggle("off", !on);
}

function status(text: string, error = false): void {
  const s = byId("cmd-status");
  s.textContent = text;
  s.style.color = error ? "#a00" : "#264";
}

// ---- The console state -------------------------------------------------------------------------

function applyState(s: ConsoleState): void {
  byId("mode").textContent =
    s.mode === "replay" ? `replay (${s.frame_count} frames)` : s.finished ? `live: ${String(s.status ?? "finished")} (Reset to run again)` : "live";
  const toggle = (id: string, on: boolean): void => {
    byId(id).classList.toggle("active", on);
  };
  toggle("btn-manual", s.manual);
  toggle("btn-pause", s.paused);
  toggle("btn-freeze", s.frozen);
  toggle("btn-record", s.recording);
  byId("recorded").textContent = String(s.recorded_frames ?? 0);
  const replay = s.mode === "replay";
  for (const id of ["btn-manual", "btn-pause", "btn-freeze", "btn-record", "btn-path", "btn-save"]) {
    byId(id).toggleAttribute("disabled", replay);
  }
  byId("btn-step").toggleAttribute("disabled", replay || !s.paused);
  byId("btn-play").hidden = !replay;
  if (!replay) stopPlaying();
  byId("rules-file").textContent = s.rules_file ? `— ${s.rules_file}` : "";
  byId("unsaved").hidden = !s.unsaved;
  monitors.setMonitors(s.monitors ?? []);
  rules.setRules(s.rules ?? []);
  graphs.setLabels((s.rules ?? []).map((r) => `${r.index} ${r.action} ${r.level}`));
  const echo = byId("echo");
  const text = (s.echo ?? []).join("\n");
  if (echo.textContent !== text) {
    echo.textContent = text;
    echo.scrollTop = echo.scrollHeight;
  }
  world.setWorld(s.world);
  stateDirtyWorld = true;
  pad.draw();
  if (!byId("q-win").hidden) updateQ();
}

function updateQ(): void {
  const q = state?.qtable ?? null;
  byId("q-info").textContent = drawQ(byId<HTMLCanvasElement>("q-map"), byId<HTMLCanvasElement>("q-zoom"), q);
  const parsed = parseQTable(q);
  byId("btn-qsave").hidden = !(parsed && parsed.canSave);
}

window.addEventListener("beforeunload", (ev) => {
  if (state?.unsaved) {
    ev.preventDefault();
    ev.returnValue = "The behaviour table has unsaved changes.";
  }
});

// ---- Drawing -----------------------------------------------------------------------------------

function render(): void {
  try {
    draw();
  } catch (e) {
    console.error("render:", e); // a malformed message must not stop the display
  }
  requestAnimationFrame(render);
}

function draw(): void {
  if (stateDirty && state) {
    stateDirty = false;
    applyState(state);
  }
  let drewFrame: Frame | null = null;
  if (pendingMap) {
    map = pendingMap;
    pendingMap = null;
  }
  if (pendingFrame) {
    frame = pendingFrame;
    pendingFrame = null;
    spatial.track(frame);
    monitors.update(frame);
    rules.update(frame);
    showDecisions(frame);
    showCollisions(frame);
    world.track(frame);
    drawGoalView(byId<HTMLCanvasElement>("goal-view"), frame);
    const [x, y, th] = frame.belief ?? frame.odometry;
    byId("frame-info").textContent =
      `frame ${frame.frame}  t ${frame.t.toFixed(2)} s  belief ${x.toFixed(3)}, ${y.toFixed(3)}, ${((th * 180) / Math.PI).toFixed(1)}°  ${frame.status}`;
    if (state?.mode === "replay") graphs.setCurrent(frame.frame);
    else graphs.addLiveFrame(frame);
    drewFrame = frame;
    spatial.draw(frame, map);
  } else if (map && map !== lastDrawnMap) {
    spatial.draw(frame, map);
  }
  lastDrawnMap = map;
  if (!byId("world-fig").hidden && (drewFrame || stateDirtyWorld)) {
    stateDirtyWorld = false;
    world.draw(frame);
  }
  if (pendingCamera) {
    drawRawImage(byId<HTMLCanvasElement>("camera-view"), pendingCamera);
    pendingCamera = null;
  }
  if (pendingEdges) {
    drawRawImage(byId<HTMLCanvasElement>("edge-view"), pendingEdges);
    pendingEdges = null;
  }
  if (!byId("graphs-win").hidden) graphs.draw();
  if (drewFrame && typeof drewFrame.wall_time_ms === "number") {
    const latency = Date.now() - drewFrame.wall_time_ms;
    stats.add(latency);
    byId("latency").textContent = `latency ${latency.toFixed(0)} ms (median ${stats.median().toFixed(0)})`;
  }
  if (drewFrame) stats.frames++;
}
requestAnimationFrame(render);

/** The rule in control, the decisions since the previous frame and the toolbar's decision (17, 21). */
function showDecisions(f: Frame): void {
  const replay = state?.mode === "replay";
  const executing = replay || !state ? null : !(state.paused || state.manual || state.frozen);
  const fd = tracker.update(f, rules.actions(), executing);
  lastDecisions = fd;
  rules.setControl(fd.inControl, f.t);
  rules.flash(fd.between);
  decisionLog.add(fd);
  byId("between-count").textContent = decisionLog.count ? `(${decisionLog.count})` : "";
  const info = byId("decision-info");
  info.textContent = `decision: ${describeDecision(f, fd.shown, { paused: Boolean(state?.paused), manual: Boolean(state?.manual), replay })}`;
  info.classList.toggle("unexecuted", fd.shown?.executed === false);
  const c = fd.inControl;
  const name = c ? (c.rule >= 0 ? `#${c.rule} ${c.action}` : `${c.action} (rule not known)`) : "";
  const e = fd.ended;
  byId("control-info").textContent = c
    ? `in control: ${name} since t ${c.since.toFixed(2)} s (${Math.max(0, f.t - c.since).toFixed(1)} s)`
    : `in control: none${e ? ` (last #${e.rule} ${e.action} from t ${e.since.toFixed(2)} s, ended)` : ""}`;
  byId("in-control").textContent = c ? `in control: ${name}` : "";
}

/** Collisions (20): a counter, and the map and the world view flash at each new one. */
function showCollisions(f: Frame): void {
  const badge = byId("bumps");
  badge.hidden = !f.collisions;
  if (!f.collisions) return;
  const { walls, objects } = f.collisions;
  badge.textContent = `bumps ${walls + objects} (walls ${walls}, objects ${objects})`;
  if (newCollisions(collisions, f.collisions) > 0) {
    spatial.flash();
    world.flash();
    for (const id of ["map", "world", "bumps"]) {
      const e = byId(id);
      e.classList.add("bump");
      setTimeout(() => e.classList.remove("bump"), 600);
    }
  }
  collisions = { walls, objects };
}

// ---- Buttons -----------------------------------------------------------------------------------

function on(id: string, f: () => void): void {
  byId(id).addEventListener("click", f);
}
on("btn-manual", () => send({ cmd: "manual", on: !state?.manual }));
on("btn-pause", () => send({ cmd: "pause", on: !state?.paused }));
on("btn-step", () => send({ cmd: "step" }));
on("btn-freeze", () => send({ cmd: "freeze", on: !state?.frozen }));
on("btn-reset", () => {
  spatial.clearThread();
  world.clearPath();
  tracker.reset();
  decisionLog.note("— reset —");
  if (state?.mode === "replay") {
    stopPlaying();
    send({ cmd: "seek", frame: 0 }); // replay: back to the first recorded frame
  } else {
    send({ cmd: "reset" });
  }
});
/** The file named on the command line when it ends with `ext`. */
function commandLineFile(ext: string): string | null {
  const text = byId<HTMLInputElement>("cmd").value.trim();
  return text && !/\s/.test(text) && text.toLowerCase().endsWith(ext) ? text : null;
}
on("btn-record", () => {
  const file = commandLineFile(".mcap");
  send(state?.recording || !file ? { cmd: "record", on: !state?.recording } : { cmd: "record", on: true, file });
});
on("btn-path", () => {
  const file = commandLineFile(".svg") ?? (byId<HTMLInputElement>("cmd").value.trim() || null);
  if (!file) {
    status("type the SVG file name on the command line first", true);
    return;
  }
  send({ cmd: "write_path", file });
});
on("btn-save", () => {
  const file = commandLineFile(".mbt");
  send(file ? { cmd: "save", file } : { cmd: "save" });
});
// Replay: play seeks frame after frame at 10 Hz.
let playTimer: ReturnType<typeof setInterval> | null = null;
function stopPlaying(): void {
  if (playTimer !== null) clearInterval(playTimer);
  playTimer = null;
  byId("btn-play").classList.remove("active");
  byId("btn-play").textContent = "Play";
}
on("btn-play", () => {
  if (playTimer !== null) {
    stopPlaying();
    return;
  }
  byId("btn-play").classList.add("active");
  byId("btn-play").textContent = "Stop";
  playTimer = setInterval(() => {
    const next = (frame?.frame ?? -1) + 1;
    if (!state || next >= (state.frame_count ?? 0)) stopPlaying();
    else send({ cmd: "seek", frame: next });
  }, 100);
});
on("btn-graphs", () => {
  const w = byId("graphs-win");
  w.hidden = !w.hidden;
  if (!w.hidden && state?.mode === "replay") send({ cmd: "timeline" });
});
on("btn-world", () => {
  const fig = byId("world-fig");
  fig.hidden = !fig.hidden;
  byId("col-map").classList.toggle("with-world", !fig.hidden);
  byId("btn-world").classList.toggle("active", !fig.hidden);
  stateDirtyWorld = true;
});
on("btn-pin", () => {
  rules.follow = !rules.follow;
  byId("btn-pin").classList.toggle("active", !rules.follow);
  if (rules.follow) rules.showControl();
});
on("in-control", () => rules.showControl());
// The echo box's tabs: the server's echo, or every decision.
for (const [tab, box] of [["tab-echo", "echo"], ["tab-decisions", "decisions"]] as const) {
  on(tab, () => {
    for (const [t, b] of [["tab-echo", "echo"], ["tab-decisions", "decisions"]]) {
      byId(t!).classList.toggle("active", t === tab);
      byId(b!).hidden = b !== box;
    }
    const e = byId(box);
    e.scrollTop = e.scrollHeight;
  });
}
// The Graphs window docks below the layout (the default) or floats, resizable from its corner.
on("btn-dock", () => setDocked(!byId("graphs-win").classList.contains("docked")));
function setDocked(docked: boolean): void {
  const w = byId("graphs-win");
  w.classList.toggle("docked", docked);
  (docked ? byId("dock") : document.body).append(w);
  byId("btn-dock").textContent = docked ? "float" : "dock";
  w.style.left = w.style.top = w.style.bottom = "";
}
setDocked(true);
{
  // The canvas is as wide as the window body (dragging its corner resizes both).
  const body = byId("graphs-win").querySelector<HTMLElement>(".window-body")!;
  new ResizeObserver(() => {
    if (body.clientWidth > 0) graphs.setWidth(body.clientWidth - 12);
  }).observe(body);
}
on("btn-q", () => {
  const w = byId("q-win");
  w.hidden = !w.hidden;
  if (!w.hidden) updateQ();
});
on("btn-qsave", () => {
  const parsed = parseQTable(state?.qtable ?? null);
  const file = commandLineFile(".q");
  send({ cmd: parsed?.saveCommand ?? "qtable_save", ...(file ? { file } : {}) });
});
for (const b of document.querySelectorAll<HTMLButtonElement>("button.close")) {
  b.addEventListener("click", () => {
    const id = b.dataset.close;
    if (id) byId(id).hidden = true;
  });
}
for (const w of document.querySelectorAll<HTMLElement>(".window")) makeDraggable(w);

function makeDraggable(w: HTMLElement): void {
  const title = w.querySelector<HTMLElement>(".window-title");
  if (!title) return;
  title.addEventListener("pointerdown", (ev) => {
    if ((ev.target as HTMLElement).tagName === "BUTTON") return;
    if (w.classList.contains("docked")) return;
    const sx = ev.clientX - w.offsetLeft;
    const sy = ev.clientY - w.offsetTop;
    w.style.bottom = "auto"; // top and left place it from now on
    const move = (e: PointerEvent): void => {
      w.style.left = `${e.clientX - sx}px`;
      w.style.top = `${e.clientY - sy}px`;
    };
    const up = (): void => {
      window.removeEventListener("pointermove", move);
      window.removeEventListener("pointerup", up);
    };
    window.addEventListener("pointermove", move);
    window.addEventListener("pointerup", up);
  });
}

// ---- Command line ------------------------------------------------------------------------------

const history: string[] = [];
let historyAt = 0;
byId<HTMLFormElement>("cmd-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  const input = byId<HTMLInputElement>("cmd");
  const line = input.value.trim();
  if (!line) return;
  if (history[history.length - 1] !== line) history.push(line);
  historyAt = history.length;
  if (runCommandLine(line)) input.value = "";
});
// Up and down in the command line recall earlier lines.
byId<HTMLInputElement>("cmd").addEventListener("keydown", (ev) => {
  if (ev.key !== "ArrowUp" && ev.key !== "ArrowDown") return;
  ev.preventDefault();
  historyAt = Math.max(0, Math.min(history.length, historyAt + (ev.key === "ArrowUp" ? -1 : 1)));
  (ev.target as HTMLInputElement).value = history[historyAt] ?? "";
});

/** Runs one command line; returns true when it was understood (and sent). */
function runCommandLine(line: string): boolean {
  if (line.startsWith("~")) {
    const support = monitors.selectedSupport(frame);
    if (support.length === 0) status("note: no monitors selected, the rule has an empty support");
    if (!/^~\S+\s+-?\d+\s+\S+/.test(line)) {
      status("rule format: ~ACTION LEVEL WEIGHT; comment  or  ~ACTION LEVEL =SCALAR:w@v,...; comment", true);
      return false;
    }
    send({ cmd: "rule_add", text: line, support });
    status(`rule sent: ${line} with ${support.map((s) => (s.value ? "" : "!") + s.name).join(" ")}`);
    return true;
  }
  const two = /^(-?\d+)\s+(\S+)$/.exec(line);
  if (two && (Number.isFinite(Number(two[2])) || two[2]!.startsWith("="))) {
    if (rules.selected === null) {
      status("select a rule panel first (click it), then type LEVEL WEIGHT", true);
      return false;
    }
    send({ cmd: "rule_set", index: rules.selected, level: Number(two[1]), weight: two[2] });
    return true;
  }
  const name = line;
  const known = (state?.actions ?? []).some((a) => a.name === name);
  if (known || /^[A-Za-z-][A-Za-z0-9_-]*$/.test(name)) {
    if (!state?.manual) status("actions from the command line need manual mode", true);
    if (!known) status(`${name}: not a known action (sent anyway)`, true);
    send({ cmd: "action", name });
    return true;
  }
  status(`not understood: ${line} (a file name here is used by Write Path)`, true);
  return false;
}

// ---- Keyboard: arrow keys drive in manual mode ---------------------------------------------

function typing(ev: KeyboardEvent): boolean {
  const t = ev.target as HTMLElement | null;
  return !!t && (t.tagName === "INPUT" || t.tagName === "TEXTAREA" || t.id === "rules");
}
window.addEventListener("keydown", (ev) => {
  if (typing(ev)) return;
  if (state?.mode === "replay") {
    // Replay: left and right arrows step through the recording.
    if ((ev.key === "ArrowLeft" || ev.key === "ArrowRight") && frame) {
      ev.preventDefault();
      const to = frame.frame + (ev.key === "ArrowLeft" ? -1 : 1) * (ev.shiftKey ? 10 : 1);
      if (to >= 0 && to < (state.frame_count ?? 0)) send({ cmd: "seek", frame: to });
    }
    return;
  }
  if (pad.key(ev, true)) ev.preventDefault();
  else if (ev.key.startsWith("Arrow") && state && !state.manual) status("the arrow keys drive in manual mode (press Manual)");
});
window.addEventListener("keyup", (ev) => {
  if (pad.key(ev, false)) ev.preventDefault();
});
window.addEventListener("blur", () => pad.releaseKeys());

// ---- Test and debugging hooks ----------------------------------------------------------------

declare global {
  interface Window {
    mblStats: { frames: number; latency_ms: number[] };
    mbl: {
      state: () => ConsoleState | null;
      frame: () => Frame | null;
      map: () => MapMsg | null;
      send: (c: Command) => void;
      graphs: Graphs;
      selected: () => string[];
      connected: () => boolean;
      decisions: () => FrameDecisions | null;
      flashes: () => Record<number, number>;
      logged: () => number;
      collisions: () => { walls: number; objects: number } | null;
    };
  }
}
window.mblStats = stats.exposed;
window.mbl = {
  state: () => state,
  frame: () => frame,
  map: () => map,
  send,
  graphs,
  selected: () => [...monitors.selected],
  connected: () => conn.connected,
  decisions: () => lastDecisions,
  flashes: () => Object.fromEntries(rules.flashes),
  logged: () => decisionLog.count,
  collisions: () => collisions,
};
