// The world as it truly is (issue 26, 23), beside the robot's map: the scene's walls and objects
// as placed (the /console state's `world`, live simulation only), the robot's true pose and path
// (the frames' `true_pose`), where odometry says it is (a hollow orange triangle: odometry starts
// at the true start pose, so the two drift apart in the same frame), where the controller believes
// it is (odometry corrected against its map: hollow green) and the camera's field of view.
// Objects are drawn where the frame's `objects` says they are now (they can be pushed),
// else as placed.
// North (+y) is up. Without a world (replay) the true path is drawn on its own.
import { robot } from "./robot";
import type { Frame, Pose, WorldMsg } from "./types";

const PATH_MAX = 20000;
const ROBOT_R = 0.09; // m, the drawn robot's size

export interface View {
  scale: number; // px per m
  x: (wx: number) => number;
  y: (wy: number) => number;
}

/** Fits the box [x0, x1] x [y0, y1] (m) into a w x h canvas with a margin, y up. */
export function fitView(x0: number, y0: number, x1: number, y1: number, w: number, h: number, margin = 10): View {
  const bw = Math.max(x1 - x0, 0.5);
  const bh = Math.max(y1 - y0, 0.5);
  const scale = Math.min((w - 2 * margin) / bw, (h - 2 * margin) / bh);
  const ox = (w - bw * scale) / 2 - x0 * scale;
  const oy = (h + bh * scale) / 2 + y0 * scale;
  return { scale, x: (wx) => ox + wx * scale, y: (wy) => oy - wy * scale };
}

/** The extent of a world: its walls, objects and start (the declared size when nothing is in it). */
export function worldBounds(w: WorldMsg): [number, number, number, number] {
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  const add = (x: number, y: number): void => {
    x0 = Math.min(x0, x);
    y0 = Math.min(y0, y);
    x1 = Math.max(x1, x);
    y1 = Math.max(y1, y);
  };
  for (const [ax, ay, bx, by] of w.walls ?? []) {
    add(ax, ay);
    add(bx, by);
  }
  for (const o of w.objects ?? []) {
    add(o.x - o.radius, o.y - o.radius);
    add(o.x + o.radius, o.y + o.radius);
  }
  if (w.start) add(w.start[0], w.start[1]);
  if (!Number.isFinite(x0)) return [0, 0, w.width || 1, w.height || 1];
  return [x0, y0, x1, y1];
}

export class WorldView {
  private readonly ctx: CanvasRenderingContext2D;
  private world: WorldMsg | null = null;
  private path: [number, number][] = [];
  private lastT = -Infinity;
  private flashUntil = 0;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
  }

  setWorld(w: WorldMsg | null | undefined): void {
    this.world = w && Array.isArray(w.walls) ? w : null;
  }

  /** Adds the frame's true pose to the path (cleared when time goes back: reset, seek). */
  track(frame: Frame): void {
    if (frame.t < this.lastT - 1e-9) this.path = [];
    this.lastT = frame.t;
    const [x, y] = frame.true_pose;
    const last = this.path[this.path.length - 1];
    if (!last || Math.hypot(last[0] - x, last[1] - y) > 0.01) {
      this.path.push([x, y]);
      if (this.path.length > PATH_MAX) this.path.splice(0, this.path.length - PATH_MAX);
    }
  }

  clearPath(): void {
    this.path = [];
    this.lastT = -Infinity;
  }

  /** A collision: the robot is drawn red for a moment. */
  flash(): void {
    this.flashUntil = performance.now() + 600;
  }

  draw(frame: Frame | null): void {
    const { ctx, canvas } = this;
    const w = canvas.width;
    const h = canvas.height;
    ctx.fillStyle = "#20242a";
    ctx.fillRect(0, 0, w, h);
    const world = this.world;
    let bounds: [number, number, number, number];
    if (world) {
      bounds = worldBounds(world);
    } else {
      const pts = [...this.path, ...(frame ? [[frame.true_pose[0], frame.true_pose[1]] as [number, number]] : [])];
      const xs = pts.map((p) => p[0]);
      const ys = pts.map((p) => p[1]);
      bounds = pts.length ? [Math.min(...xs) - 1, Math.min(...ys) - 1, Math.max(...xs) + 1, Math.max(...ys) + 1] : [-1, -1, 1, 1];
    }
    const v = fitView(bounds[0], bounds[1], bounds[2], bounds[3], w, h, 12);
    if (world) {
      ctx.strokeStyle = "#d8d8d8";
      ctx.lineCap = "round";
      ctx.lineWidth = Math.max(2, 0.02 * v.scale);
      ctx.beginPath();
      for (const [ax, ay, bx, by] of world.walls) {
        ctx.moveTo(v.x(ax), v.y(ay));
        ctx.lineTo(v.x(bx), v.y(by));
      }
      ctx.stroke();
      if (world.target) {
        // the target zone (A2): a dashed green ring of its radius
        ctx.strokeStyle = "#1eaa3c";
        ctx.lineWidth = 2;
        ctx.setLineDash([6, 4]);
        ctx.beginPath();
        ctx.arc(v.x(world.target.x), v.y(world.target.y), world.target.radius * v.scale, 0, 2 * Math.PI);
        ctx.stroke();
        ctx.setLineDash([]);
      }
      (world.objects ?? []).forEach((placed, i) => {
        const now = frame?.objects?.[i];
        const o = now ? { ...placed, x: now[0], y: now[1], phi: now[2] } : placed;
        const r = Math.max(3, o.radius * v.scale);
        ctx.fillStyle = /^#[0-9a-f]{6}$/i.test(o.colour) ? o.colour : "#e01414";
        ctx.strokeStyle = "#fff";
        ctx.lineWidth = 1;
        ctx.beginPath();
        if (o.kind === "box") {
          // a square of half side `radius`, turned by phi
          for (let k = 0; k < 4; ++k) {
            const a = o.phi + Math.PI / 4 + (k * Math.PI) / 2;
            const px = v.x(o.x) + Math.SQRT2 * r * Math.cos(a);
            const py = v.y(o.y) - Math.SQRT2 * r * Math.sin(a);
            if (k === 0) ctx.moveTo(px, py);
            else ctx.lineTo(px, py);
          }
          ctx.closePath();
        } else {
          ctx.arc(v.x(o.x), v.y(o.y), r, 0, 2 * Math.PI);
        }
        ctx.fill();
        ctx.stroke();
      });
      if (world.start) drawRobot(ctx, v, world.start, "#6c7", false, 0.6);
    } else {
      ctx.fillStyle = "#ccc";
      ctx.font = "12px sans-serif";
      ctx.fillText("true world not available here (replay): true path only", 8, 16);
    }
    // The true path.
    ctx.strokeStyle = "#4fc3ff";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    this.path.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(v.x(x), v.y(y)) : ctx.lineTo(v.x(x), v.y(y))));
    ctx.stroke();
    if (!frame) return;
    const [tx, ty, tth] = frame.true_pose;
    // The camera's field of view from the true pose.
    const pan = tth + (frame.camera_pan ?? 0);
    const reach = 1.0 * v.scale;
    ctx.fillStyle = "rgba(255, 255, 255, 0.12)";
    ctx.beginPath();
    ctx.moveTo(v.x(tx), v.y(ty));
    ctx.arc(v.x(tx), v.y(ty), reach, -(pan + robot.hfov / 2), -(pan - robot.hfov / 2));
    ctx.closePath();
    ctx.fill();
    // Where odometry says the robot is, where the controller believes it is, then the robot itself.
    drawRobot(ctx, v, frame.odometry, "#ffb347", false);
    if (frame.belief) drawRobot(ctx, v, frame.belief, "#5fd38d", false);
    const bump = performance.now() < this.flashUntil;
    drawRobot(ctx, v, frame.true_pose, bump ? "#ff2020" : "#ffffff", true, bump ? 1.6 : 1);
  }
}

/** The robot as a triangle heading theta, filled or hollow. */
function drawRobot(ctx: CanvasRenderingContext2D, v: View, pose: Pose, colour: string, filled: boolean, size = 1): void {
  const [x, y, th] = pose;
  const r = Math.max(7, ROBOT_R * v.scale) * size;
  const pt = (a: number, k: number): [number, number] => [v.x(x) + k * r * Math.cos(th + a), v.y(y) - k * r * Math.sin(th + a)];
  ctx.beginPath();
  const [ax, ay] = pt(0, 1.2);
  ctx.moveTo(ax, ay);
  for (const a of [2.5, -2.5]) {
    const [px, py] = pt(a, 0.9);
    ctx.lineTo(px, py);
  }
  ctx.closePath();
  if (filled) {
    ctx.fillStyle = colour;
    ctx.fill();
  } else {
    ctx.strokeStyle = colour;
    ctx.lineWidth = 1.5;
    ctx.stroke();
  }
}
