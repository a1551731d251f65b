// The Graphs (replayer) window: rows are rules, columns recorded frames; applicable light blue,
// competing blue with its share of the weight in dark blue, chosen framed orange. Dragging the
// black bar seeks (replay mode): the server sends that frame's /frame, /map and images, which
// restore the spatial map, the views and the monitor states.
import type { Frame, Timeline } from "./types";

const ROW_H = 9;
const LABEL_W = 110;
const LIVE_MAX = 3000; // live mode: frames kept

export class Graphs {
  private status: string[] = [];
  private chosen: number[] = [];
  private probs: Map<number, number>[] = [];
  private frames = 0;
  private labels: string[] = [];
  current = 0;
  private dragging = false;
  private lastSeek = 0;
  private pendingSeek: number | null = null;
  private readonly ctx: CanvasRenderingContext2D;
  private dirty = true;
  private liveBase = -1;

  constructor(
    private readonly canvas: HTMLCanvasElement,
    private readonly seek: (frame: number) => void,
    private readonly seekable: () => boolean,
  ) {
    const ctx = canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
    canvas.addEventListener("pointerdown", (ev) => {
      if (!this.seekable() || this.frames === 0) return;
      this.dragging = true;
      canvas.setPointerCapture(ev.pointerId);
      this.dragTo(ev, false);
    });
    canvas.addEventListener("pointermove", (ev) => {
      if (this.dragging) this.dragTo(ev, false);
    });
    const end = (ev: PointerEvent): void => {
      if (!this.dragging) return;
      this.dragging = false;
      this.dragTo(ev, true);
    };
    canvas.addEventListener("pointerup", end);
    canvas.addEventListener("pointercancel", end);
  }

  /** The canvas width in px (the window's, when it is resized). */
  setWidth(px: number): void {
    const w = Math.max(300, Math.round(px));
    if (this.canvas.width === w) return;
    this.canvas.width = w;
    this.dirty = true;
  }

  setLabels(labels: string[]): void {
    if (labels.join("\n") === this.labels.join("\n")) return;
    this.labels = labels;
    this.dirty = true;
  }

  /** A /timeline message (maybe one piece of several, with `offset`). */
  setTimeline(t: Timeline): void {
    const off = t.offset ?? 0;
    if (off === 0) {
      this.status = [];
      this.chosen = [];
      this.probs = [];
    }
    this.frames = t.frames;
    const n = t.status.length;
    for (let i = 0; i < n; ++i) {
      this.status[off + i] = t.status[i] ?? "";
      this.chosen[off + i] = t.chosen?.[i] ?? -1;
      const m = new Map<number, number>();
      for (const [r, , p] of t.weights?.[i] ?? []) m.set(r, p);
      this.probs[off + i] = m;
    }
    this.dirty = true;
  }

  /** Live mode: the frames seen so far make the timeline. */
  addLiveFrame(f: Frame): void {
    if (this.liveBase < 0 || f.frame < this.liveBase + this.frames - 1 || f.frame - this.liveBase >= LIVE_MAX) {
      // first frame, reset, or too long: start again
      this.liveBase = f.frame;
      this.status = [];
      this.chosen = [];
      this.probs = [];
      this.frames = 0;
    }
    const i = f.frame - this.liveBase;
    this.status[i] = f.decision.status;
    this.chosen[i] = f.decision.chosen;
    const m = new Map<number, number>();
    for (const [r, , p] of f.decision.weights) m.set(r, p);
    this.probs[i] = m;
    this.frames = i + 1;
    this.current = i;
    this.dirty = true;
  }

  setCurrent(frame: number): void {
    if (this.dragging || frame === this.current) return;
    this.current = frame;
    this.dirty = true;
  }

  /** The chosen rule at a frame (-1: none or unknown). */
  chosenAt(frame: number): number {
    return this.chosen[frame] ?? -1;
  }

  get frameCount(): number {
    return this.frames;
  }

  private columnWidth(): number {
    return this.frames > 0 ? (this.canvas.width - LABEL_W) / this.frames : 1;
  }

  /** The x of a frame's bar (canvas px). */
  barX(frame: number): number {
    return LABEL_W + (frame + 0.5) * this.columnWidth();
  }

  private dragTo(ev: PointerEvent, final: boolean): void {
    const rect = this.canvas.getBoundingClientRect();
    const x = ((ev.clientX - rect.left) / rect.width) * this.canvas.width;
    const frame = Math.max(0, Math.min(this.frames - 1, Math.floor((x - LABEL_W) / this.columnWidth())));
    this.current = frame;
    this.dirty = true;
    const now = performance.now();
    if (final || now - this.lastSeek > 60) {
      this.lastSeek = now;
      this.pendingSeek = null;
      this.seek(frame);
    } else {
      this.pendingSeek = frame;
      setTimeout(() => {
        if (this.pendingSeek !== null) {
          const f = this.pendingSeek;
          this.pendingSeek = null;
          this.lastSeek = performance.now();
          this.seek(f);
        }
      }, 70);
    }
  }

  draw(): void {
    if (!this.dirty) return;
    this.dirty = false;
    let rows = Math.max(this.labels.length, 1);
    for (let f = 0; f < this.frames; ++f) rows = Math.max(rows, this.status[f]?.length ?? 0);
    const height = rows * ROW_H + 16;
    if (this.canvas.height !== height) this.canvas.height = height;
    const { ctx, canvas } = this;
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.font = "8px sans-serif";
    ctx.fillStyle = "#000";
    for (let r = 0; r < rows; ++r) ctx.fillText((this.labels[r] ?? `rule ${r}`).slice(0, 22), 2, r * ROW_H + ROW_H - 1);
    const cw = this.columnWidth();
    for (let f = 0; f < this.frames; ++f) {
      const s = this.status[f];
      if (!s) continue;
      const x = LABEL_W + f * cw;
      const w = Math.max(cw, 1);
      for (let r = 0; r < s.length; ++r) {
        const letter = s[r];
        const y = r * ROW_H;
        if (letter === "a") {
          ctx.fillStyle = "#bfe3ff";
          ctx.fillRect(x, y + 1, w, ROW_H - 2);
        } else if (letter === "c" || letter === "C") {
          ctx.fillStyle = "#4f8ff0";
          ctx.fillRect(x, y + 1, w, ROW_H - 2);
          const p = this.probs[f]?.get(r) ?? 0;
          ctx.fillStyle = "#0a2a8a";
          const ph = (ROW_H - 2) * p;
          ctx.fillRect(x, y + 1 + (ROW_H - 2) - ph, w, ph);
          if (letter === "C") {
            ctx.strokeStyle = "#ff8800";
            ctx.lineWidth = Math.min(2, Math.max(1, cw / 3));
            ctx.strokeRect(x + 0.5, y + 1.5, Math.max(w - 1, 0.5), ROW_H - 3);
          }
        }
      }
    }
    // The black bar.
    if (this.frames > 0) {
      const bx = this.barX(this.current);
      ctx.fillStyle = "#000";
      ctx.fillRect(bx - 1.5, 0, 3, canvas.height);
      ctx.font = "10px sans-serif";
      ctx.fillText(`frame ${this.current + Math.max(0, this.liveBase)}`, Math.min(bx + 4, canvas.width - 60), canvas.height - 3);
    } else {
      ctx.fillText("no frames", LABEL_W + 4, 12);
    }
  }
}
