import { star } from "./map";

// The Q window: each learnt state drawn where it lies (robot-centred polar position), coloured by
// max_a Q, a line from each state to its next best state, and a zoomed view of the inner rings.
// The /console "qtable" is drawn when the server supplies one; otherwise "no Q-table loaded".

export interface QState {
  x: number; // m, where the state lies (robot frame or map frame, as the server gives it)
  y: number;
  value: number; // max_a Q
  next: number | null; // index of the next best state
  ring?: number;
  outcome?: string; // continue | reached | left
  label?: string;
}

/** Normalises the server's qtable (tolerant of a few shapes) into states; null when absent. */
/** While learning: the state the robot's action was chosen in, the state it should lead to, the
 *  goal (robot frame, m) and the states the greedy policy expects to pass from here. */
export interface QCurrent {
  from: number;
  to: number | null;
  goal: [number, number];
  path: number[];
}

export interface ParsedQ {
  states: QState[];
  current: QCurrent | null;
  learning: string; // "" or e.g. "learning: 1200 steps, 150 goals"
  canSave: boolean;
  saveCommand: string;
  title: string;
  rings: number[]; // ring edge radii, m (when given)
}

export function parseQTable(q: unknown): ParsedQ | null {
  if (!q || typeof q !== "object") return null;
  const o = q as Record<string, unknown>;
  const raw = (o.states ?? o.cells ?? null) as unknown;
  if (!Array.isArray(raw)) return null;
  const states: QState[] = [];
  for (const s of raw) {
    if (Array.isArray(s)) {
      states.push({ x: Number(s[0]), y: Number(s[1]), value: Number(s[2] ?? 0), next: s[3] === undefined || s[3] === null ? null : Number(s[3]) });
    } else if (s && typeof s === "object") {
      const r = s as Record<string, unknown>;
      let x = Number(r.x ?? NaN);
      let y = Number(r.y ?? NaN);
      if (!Number.isFinite(x) && Array.isArray(r.position)) {
        x = Number(r.position[0]);
        y = Number(r.position[1]);
      }
      if (!Number.isFinite(x) && r.range !== undefined && r.bearing !== undefined) {
        x = Number(r.range) * Math.cos(Number(r.bearing));
        y = Number(r.range) * Math.sin(Number(r.bearing));
      }
      let value = Number(r.value ?? r.max_q ?? r.v ?? NaN);
      if (!Number.isFinite(value) && Array.isArray(r.q)) value = Math.max(...(r.q as number[]).map(Number));
      const next = r.next ?? r.next_best ?? null;
      states.push({
        x,
        y,
        value: Number.isFinite(value) ? value : 0,
        next: next === null || next === undefined ? null : Number(next),
        ...(typeof r.ring === "number" ? { ring: r.ring } : {}),
        ...(typeof r.outcome === "string" ? { outcome: r.outcome } : {}),
        ...(r.label !== undefined ? { label: String(r.label) } : r.name !== undefined ? { label: String(r.name) } : {}),
      });
    }
  }
  const edges = (o.ring_edges ?? o.edges ?? o.rings) as unknown; // radii (a ring count is ignored)
  let rings = Array.isArray(edges) ? edges.map(Number).filter(Number.isFinite) : [];
  if (rings.length === 0) {
    // Guide circles through the rings' cell centres (and the horizon when given).
    const byRing = new Map<number, number[]>();
    for (const s of states) if (s.ring !== undefined) byRing.set(s.ring, [...(byRing.get(s.ring) ?? []), Math.hypot(s.x, s.y)]);
    rings = [...byRing.values()].map((d) => d.reduce((a, b) => a + b, 0) / d.length);
    if (typeof o.horizon === "number") rings.push(o.horizon);
  }
  let current: QCurrent | null = null;
  const c = o.current as Record<string, unknown> | null | undefined;
  if (c && typeof c === "object" && typeof c.from === "number" && Array.isArray(c.goal)) {
    current = {
      from: c.from,
      to: typeof c.to === "number" ? c.to : null,
      goal: [Number(c.goal[0]), Number(c.goal[1])],
      path: Array.isArray(c.path) ? c.path.map(Number).filter(Number.isInteger) : [],
    };
  }
  const learning = o.learning ? `learning: ${Number(o.steps ?? 0)} steps, ${Number(o.episodes ?? 0)} goals` : "";
  return {
    current,
    learning,
    states: states.filter((s) => Number.isFinite(s.x) && Number.isFinite(s.y)),
    canSave: Boolean(o.can_save ?? o.save_command ?? false),
    saveCommand: typeof o.save_command === "string" ? o.save_command : "qtable_save",
    title: String(o.file ?? o.name ?? "Q-table"),
    rings,
  };
}

function colour(t: number): string {
  // blue (low) -> yellow -> red (high)
  const c = Math.max(0, Math.min(1, t));
  const r = Math.round(255 * Math.min(1, 2 * c));
  const g = Math.round(255 * (c < 0.5 ? 2 * c : 2 - 2 * c) * 0.9 + 30);
  const b = Math.round(255 * Math.max(0, 1 - 2 * c));
  return `rgb(${r},${g},${b})`;
}

export function drawQ(canvas: HTMLCanvasElement, zoom: HTMLCanvasElement, q: unknown): string {
  const parsed = parseQTable(q);
  for (const [cv, zoomed] of [
    [canvas, false],
    [zoom, true],
  ] as const) {
    const ctx = cv.getContext("2d");
    if (!ctx) continue;
    ctx.fillStyle = "#000";
    ctx.fillRect(0, 0, cv.width, cv.height);
    ctx.fillStyle = "#ccc";
    ctx.font = "12px sans-serif";
    if (!parsed || parsed.states.length === 0) {
      if (!zoomed) ctx.fillText("no Q-table loaded", 10, 20);
      continue;
    }
    const { states } = parsed;
    let extent = 0;
    for (const s of states) extent = Math.max(extent, Math.abs(s.x), Math.abs(s.y));
    if (zoomed) {
      // The inner rings: the first four (by the states' ring numbers when given).
      const inner = states.filter((s) => s.ring !== undefined && s.ring < 4);
      if (inner.length) extent = Math.max(...inner.map((s) => Math.hypot(s.x, s.y))) * 1.15;
      else extent = parsed.rings.length > 4 ? parsed.rings[Math.min(4, parsed.rings.length - 1)]! : extent / 4;
    }
    extent = Math.max(extent, 1e-3) * 1.05;
    const scale = Math.min(cv.width, cv.height) / 2 / extent;
    const sx = (s: QState): number => cv.width / 2 - s.y * scale;
    const sy = (s: QState): number => cv.height / 2 - s.x * scale;
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of states) {
      lo = Math.min(lo, s.value);
      hi = Math.max(hi, s.value);
    }
    const span = hi > lo ? hi - lo : 1;
    ctx.strokeStyle = "#333";
    for (const r of parsed.rings) {
      ctx.beginPath();
      ctx.arc(cv.width / 2, cv.height / 2, r * scale, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.strokeStyle = "rgba(255,255,255,0.35)";
    ctx.lineWidth = 1;
    const origin: QState = { x: 0, y: 0, value: 0, next: null };
    for (const s of states) {
      // A line to the state the best action leads to (to the robot when it reaches the goal).
      const n = s.next !== null ? states[s.next] : s.outcome === "reached" ? origin : undefined;
      if (!n) continue;
      ctx.beginPath();
      ctx.moveTo(sx(s), sy(s));
      ctx.lineTo(sx(n), sy(n));
      ctx.stroke();
    }
    for (const s of states) {
      ctx.fillStyle = colour((s.value - lo) / span);
      ctx.beginPath();
      ctx.arc(sx(s), sy(s), zoomed ? 4 : 3, 0, 2 * Math.PI);
      ctx.fill();
    }
    const cur = parsed.current;
    if (cur) {
      // The expected trajectory from the goal's position through the greedy policy's states.
      const goal: QState = { x: cur.goal[0], y: cur.goal[1], value: 0, next: null };
      ctx.strokeStyle = "#ffd700";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(sx(goal), sy(goal));
      for (const k of cur.path) {
        const p = states[k];
        if (p) ctx.lineTo(sx(p), sy(p));
      }
      ctx.stroke();
      ctx.lineWidth = 1;
      const ring = (k: number | null, style: string): void => {
        const p = k === null ? undefined : states[k];
        if (!p) return;
        ctx.strokeStyle = style;
        ctx.lineWidth = 2;
        ctx.beginPath();
        ctx.arc(sx(p), sy(p), zoomed ? 8 : 6, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.lineWidth = 1;
      };
      ring(cur.from, "#fff"); // from: where the action was chosen
      ring(cur.to, "#00e676"); // to: where it should lead
      star(ctx, sx(goal), sy(goal), zoomed ? 7 : 5, "#ffd700");
    }
    ctx.fillStyle = "#fff";
    ctx.beginPath();
    ctx.moveTo(cv.width / 2, cv.height / 2 - 7);
    ctx.lineTo(cv.width / 2 - 4, cv.height / 2 + 4);
    ctx.lineTo(cv.width / 2 + 4, cv.height / 2 + 4);
    ctx.fill();
    ctx.fillStyle = "#ccc";
    ctx.fillText(zoomed ? "inner rings" : `${states.length} states, max Q ${lo.toFixed(2)}..${hi.toFixed(2)}`, 6, 14);
  }
  if (!parsed) return "no Q-table loaded";
  return `${parsed.title}: ${parsed.states.length} states${parsed.learning ? ` (${parsed.learning})` : ""}`;
}
