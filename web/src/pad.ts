// The action selection pad (dissertation 2.4): press and hold to set (v, ω); the forward speed
// grows with the distance from the pad's bottom centre, the turn rate with the angle from the
// vertical (zero straight up, full clockwise/anticlockwise at the right/left edge). The arrow
// keys drive too. Both only in manual mode (the caller checks).

import { robot } from "./robot";

// The defaults of the robot's limits (the pad then follows the server's "robot").
export const V_MAX = robot.maxSpeed; // m/s (the server clamps to the robot's limits too)
export const OMEGA_MAX = robot.maxTurn; // rad/s

export type Drive = (v: number, omega: number) => void;

/** (v, ω) for a point on the pad, relative to its bottom centre (x right, up positive). */
export function padCommand(x: number, up: number, radius: number): { v: number; omega: number } {
  const r = Math.min(1, Math.hypot(x, up) / radius);
  const angle = Math.atan2(x, Math.max(0, up)); // 0 straight up, +pi/2 right
  const v = robot.maxSpeed * r;
  const omega = -robot.maxTurn * Math.max(-1, Math.min(1, angle / (Math.PI / 2)));
  return { v: round(v), omega: round(omega) };
}

function round(x: number): number {
  return Math.round(x * 1000) / 1000 || 0;
}

export class Pad {
  private readonly ctx: CanvasRenderingContext2D;
  private holding = false;
  private last: { v: number; omega: number } | null = null;
  private lastSent = 0;
  private keys = new Set<string>();

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly enabled: () => boolean,
    private readonly drive: Drive,
  ) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
    canvas.addEventListener("pointerdown", (ev) => {
      if (!this.enabled()) return;
      this.holding = true;
      canvas.setPointerCapture(ev.pointerId);
      this.fromPointer(ev, true);
    });
    canvas.addEventListener("pointermove", (ev) => {
      if (this.holding) this.fromPointer(ev, false);
    });
    const release = (): void => {
      if (!this.holding) return;
      this.holding = false;
      this.send(0, 0, true);
      this.draw();
    };
    canvas.addEventListener("pointerup", release);
    canvas.addEventListener("pointercancel", release);
    this.draw();
  }

  private fromPointer(ev: PointerEvent, force: boolean): void {
    const rect = this.canvas.getBoundingClientRect();
    const x = ((ev.clientX - rect.left) / rect.width) * this.canvas.width - this.canvas.width / 2;
    const up = this.canvas.height - ((ev.clientY - rect.top) / rect.height) * this.canvas.height;
    const { v, omega } = padCommand(x, up, this.canvas.height);
    this.send(v, omega, force);
    this.draw(x, up);
  }

  private send(v: number, omega: number, force: boolean): void {
    const now = performance.now();
    if (!force && this.last && this.last.v === v && this.last.omega === omega) return;
    if (!force && now - this.lastSent < 80) return;
    this.last = { v, omega };
    this.lastSent = now;
    this.drive(v, omega);
  }

  /** Arrow keys: returns true when the key was used. */
  key(ev: KeyboardEvent, down: boolean): boolean {
    if (!["ArrowUp", "ArrowDown", "ArrowLeft", "ArrowRight"].includes(ev.key)) return false;
    if (!this.enabled()) return false;
    if (down) {
      if (this.keys.has(ev.key)) return true; // auto-repeat
      this.keys.add(ev.key);
    } else {
      this.keys.delete(ev.key);
    }
    let v = 0;
    let omega = 0;
    if (this.keys.has("ArrowUp")) v += robot.maxSpeed * 0.6;
    if (this.keys.has("ArrowDown")) v -= robot.maxSpeed * 0.4;
    if (this.keys.has("ArrowLeft")) omega += robot.maxTurn * 0.5;
    if (this.keys.has("ArrowRight")) omega -= robot.maxTurn * 0.5;
    this.send(round(v), round(omega), true);
    return true;
  }

  /** Stops the key drive (e.g. when the window loses focus). */
  releaseKeys(): void {
    if (this.keys.size === 0) return;
    this.keys.clear();
    this.send(0, 0, true);
  }

  draw(x?: number, up?: number): void {
    const { ctx, canvas } = this;
    const w = canvas.width;
    const h = canvas.height;
    ctx.fillStyle = this.enabled() ? "#20262e" : "#15181c";
    ctx.fillRect(0, 0, w, h);
    ctx.strokeStyle = "#445";
    ctx.beginPath();
    ctx.arc(w / 2, h, h, Math.PI, 2 * Math.PI);
    ctx.moveTo(w / 2, h);
    ctx.lineTo(w / 2, 0);
    ctx.stroke();
    ctx.fillStyle = "#889";
    ctx.font = "10px sans-serif";
    ctx.fillText(this.enabled() ? "press and hold" : "manual mode off", 4, 12);
    if (x !== undefined && up !== undefined && this.holding) {
      ctx.strokeStyle = "#ff9900";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(w / 2, h);
      ctx.lineTo(w / 2 + x, h - up);
      ctx.stroke();
      ctx.lineWidth = 1;
      if (this.last) ctx.fillText(`v ${this.last.v.toFixed(2)}  ω ${this.last.omega.toFixed(2)}`, 4, h - 4);
    }
  }
}
