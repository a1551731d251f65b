// The spatial map (dissertation 2.4.1): the robot at the centre heading up, obstacle boundaries
// from the camera (white) and the PSDs (orange), accessible area grey, areas of interest yellow,
// unknown directions as red arcs, the camera's field of view as a white outline, the thread
// (light blue, tea where no area of interest was visible), the interim goal (yellow star for a
// point, double green arrow for a heading) and the goal (red star when its distance is known,
// double red arrow when only its bearing is). A collision rings the robot red for a moment.
import { robot } from "./robot";
import type { Frame, MapMsg } from "./types";

const HORIZON_M = 2.0;
const THREAD_MAX = 3000;

const SOURCE_COLOURS: Record<number, string> = {
  1: "#ffffff", // camera boundary
  2: "#ff9900", // PSD boundary
  3: "#5a6e88", // camera saw free floor
  4: "#6b5a3a", // PSD saw nothing
};

interface ThreadPoint {
  x: number;
  y: number;
  interest: boolean;
}

export class SpatialMap {
  private readonly ctx: CanvasRenderingContext2D;
  private thread: ThreadPoint[] = [];
  private lastFrame = -1;
  private flashUntil = 0;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
  }

  /** Adds the frame's pose to the thread (cleared when the frames jump: reset, seek). */
  track(frame: Frame): void {
    if (frame.frame < this.lastFrame || frame.frame > this.lastFrame + 50) this.thread = [];
    this.lastFrame = frame.frame;
    const [x, y] = frame.belief ?? frame.odometry;
    const last = this.thread[this.thread.length - 1];
    if (!last || Math.hypot(last.x - x, last.y - y) > 0.01) {
      this.thread.push({ x, y, interest: frame.interest });
      if (this.thread.length > THREAD_MAX) this.thread.splice(0, this.thread.length - THREAD_MAX);
    }
  }

  /** A collision: a red ring around the robot for a moment. */
  flash(): void {
    this.flashUntil = performance.now() + 600;
  }

  clearThread(): void {
    this.thread = [];
    this.lastFrame = -1;
  }

  draw(frame: Frame | null, map: MapMsg | null): void {
    const { ctx, canvas } = this;
    const w = canvas.width;
    const h = canvas.height;
    const cx = w / 2;
    const cy = h / 2;
    const scale = (Math.min(w, h) / 2 - 12) / (HORIZON_M * 1.05); // px per m
    // Robot frame (x forward, y left, m) to canvas.
    const sx = (_xr: number, yr: number): number => cx - yr * scale;
    const sy = (xr: number, _yr: number): number => cy - xr * scale;
    const polar = (a: number, r: number): [number, number] => [sx(r * Math.cos(a), r * Math.sin(a)), sy(r * Math.cos(a), r * Math.sin(a))];

    ctx.fillStyle = "#000";
    ctx.fillRect(0, 0, w, h);
    // Awareness horizon.
    ctx.strokeStyle = "#222";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.arc(cx, cy, HORIZON_M * scale, 0, 2 * Math.PI);
    ctx.stroke();

    if (map) {
      const n = map.ranges.length;
      const step = n > 1 ? (map.end_angle - map.start_angle) / (n - 1) : (2 * Math.PI) / 360;
      const angle = (i: number): number => map.start_angle + i * step;
      // Accessible area: grey.
      ctx.fillStyle = "#555";
      ctx.beginPath();
      for (let i = 0; i <= n; ++i) {
        const k = i % n;
        const [px, py] = polar(angle(k), (map.accessible_mm[k] ?? 0) / 1000);
        if (i === 0) ctx.moveTo(px, py);
        else ctx.lineTo(px, py);
      }
      ctx.closePath();
      ctx.fill();
      // Areas of interest: yellow wedges ending at the interest distance.
      ctx.fillStyle = "rgba(255, 220, 0, 0.75)";
      for (let k = 0; k < n; ++k) {
        const mm = map.interest_mm[k] ?? 0;
        if (mm <= 0) continue;
        const r1 = mm / 1000;
        const r0 = Math.max(0, r1 - 0.25);
        const a0 = angle(k) - step / 2;
        const a1 = angle(k) + step / 2;
        ctx.beginPath();
        let [px, py] = polar(a0, r0);
        ctx.moveTo(px, py);
        [px, py] = polar(a0, r1);
        ctx.lineTo(px, py);
        [px, py] = polar(a1, r1);
        ctx.lineTo(px, py);
        [px, py] = polar(a1, r0);
        ctx.lineTo(px, py);
        ctx.closePath();
        ctx.fill();
      }
      // Unknown directions: red arcs just beyond the horizon.
      ctx.strokeStyle = "#e02020";
      ctx.lineWidth = 4;
      const rr = HORIZON_M * 1.02 * scale;
      for (let k = 0; k < n; ++k) {
        if (map.unknown[k] !== "1") continue;
        // Canvas angles run clockwise from +x (screen right); robot angle a (anticlockwise from up)
        // is at canvas angle -(a + pi/2).
        const a = angle(k);
        ctx.beginPath();
        ctx.arc(cx, cy, rr, -(a + step / 2) - Math.PI / 2, -(a - step / 2) - Math.PI / 2);
        ctx.stroke();
      }
      // Boundary points by source, fading with age.
      for (let k = 0; k < n; ++k) {
        const r = map.ranges[k] ?? 0;
        const src = map.intensities[k] ?? 0;
        if (r <= 0 || src === 0) continue;
        const colour = SOURCE_COLOURS[src];
        if (!colour) continue;
        const age = map.age_mm[k] ?? 0;
        ctx.globalAlpha = Math.max(0.3, 1 - age / 1500);
        ctx.fillStyle = colour;
        const [px, py] = polar(angle(k), r);
        const size = src <= 2 ? 3 : 2;
        ctx.fillRect(px - size / 2, py - size / 2, size, size);
      }
      ctx.globalAlpha = 1;
    }

    if (frame) {
      const [ox, oy, oth] = frame.belief ?? frame.odometry;
      const c = Math.cos(oth);
      const s = Math.sin(oth);
      const toRobot = (x: number, y: number): [number, number] => {
        const dx = x - ox;
        const dy = y - oy;
        return [c * dx + s * dy, -s * dx + c * dy];
      };
      // Thread.
      ctx.lineWidth = 2;
      for (let i = 1; i < this.thread.length; ++i) {
        const a = this.thread[i - 1]!;
        const b = this.thread[i]!;
        const [ax, ay] = toRobot(a.x, a.y);
        const [bx, by] = toRobot(b.x, b.y);
        ctx.strokeStyle = b.interest ? "#7fd4ff" : "#c8a26a";
        ctx.beginPath();
        ctx.moveTo(sx(ax, ay), sy(ax, ay));
        ctx.lineTo(sx(bx, by), sy(bx, by));
        ctx.stroke();
      }
      // Camera field of view.
      const pan = frame.camera_pan ?? 0;
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 1;
      ctx.beginPath();
      const near = 0.15;
      const far = HORIZON_M;
      let [px, py] = polar(pan + robot.hfov / 2, near);
      ctx.moveTo(px, py);
      [px, py] = polar(pan + robot.hfov / 2, far);
      ctx.lineTo(px, py);
      [px, py] = polar(pan - robot.hfov / 2, far);
      ctx.lineTo(px, py);
      [px, py] = polar(pan - robot.hfov / 2, near);
      ctx.lineTo(px, py);
      ctx.closePath();
      ctx.stroke();
      // Interim goal.
      const ig = frame.interim;
      if (ig.kind === "point") {
        const [rx, ry] = toRobot(ig.point[0], ig.point[1]);
        star(ctx, sx(rx, ry), sy(rx, ry), 9, "#ffe600");
      } else if (ig.kind === "heading") {
        doubleArrow(ctx, cx, cy, ig.heading - oth, 0.6 * HORIZON_M * scale, "#20d040");
      }
      // The goal.
      const g = frame.goal;
      if (g.visible) {
        if (g.distance !== null && g.distance !== undefined) {
          const [gx, gy] = polar(g.bearing, Math.min(g.distance, HORIZON_M * 1.1));
          star(ctx, gx, gy, 10, "#ff2020");
        } else {
          doubleArrow(ctx, cx, cy, g.bearing, 0.85 * HORIZON_M * scale, "#ff2020");
        }
      }
    }
    // The robot: a white triangle heading up.
    ctx.fillStyle = "#fff";
    ctx.beginPath();
    ctx.moveTo(cx, cy - 10);
    ctx.lineTo(cx - 6, cy + 6);
    ctx.lineTo(cx + 6, cy + 6);
    ctx.closePath();
    ctx.fill();
    if (performance.now() < this.flashUntil) {
      ctx.strokeStyle = "#ff2020";
      ctx.lineWidth = 4;
      ctx.beginPath();
      ctx.arc(cx, cy, 22, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.strokeRect(2, 2, w - 4, h - 4);
    }
  }
}

export function star(ctx: CanvasRenderingContext2D, x: number, y: number, r: number, colour: string): void {
  ctx.fillStyle = colour;
  ctx.beginPath();
  for (let i = 0; i < 10; ++i) {
    const a = (i * Math.PI) / 5 - Math.PI / 2;
    const rad = i % 2 === 0 ? r : r * 0.45;
    const px = x + rad * Math.cos(a);
    const py = y + rad * Math.sin(a);
    if (i === 0) ctx.moveTo(px, py);
    else ctx.lineTo(px, py);
  }
  ctx.closePath();
  ctx.fill();
}

/** A double arrow from the centre in robot direction a (rad anticlockwise from the heading). */
function doubleArrow(ctx: CanvasRenderingContext2D, cx: number, cy: number, a: number, len: number, colour: string): void {
  const dx = -Math.sin(a);
  const dy = -Math.cos(a);
  const ex = cx + dx * len;
  const ey = cy + dy * len;
  ctx.strokeStyle = colour;
  ctx.lineWidth = 2.5;
  ctx.beginPath();
  ctx.moveTo(cx + dx * 14, cy + dy * 14);
  ctx.lineTo(ex, ey);
  for (const back of [0, 10]) {
    const hx = ex - dx * back;
    const hy = ey - dy * back;
    ctx.moveTo(hx - dx * 10 + dy * 7, hy - dy * 10 - dx * 7);
    ctx.lineTo(hx, hy);
    ctx.lineTo(hx - dx * 10 - dy * 7, hy - dy * 10 + dx * 7);
  }
  ctx.stroke();
}
