// Frame-to-screen latency: Date.now() - the frame's wall_time_ms after it was drawn.
const KEEP = 10000;

export class LatencyStats {
  readonly exposed: { frames: number; latency_ms: number[] } = { frames: 0, latency_ms: [] };

  get frames(): number {
    return this.exposed.frames;
  }
  set frames(n: number) {
    this.exposed.frames = n;
  }

  add(ms: number): void {
    const l = this.exposed.latency_ms;
    l.push(ms);
    if (l.length > KEEP) l.splice(0, l.length - KEEP);
  }

  median(): number {
    const l = this.exposed.latency_ms.slice(-200).sort((a, b) => a - b);
    return l.length ? l[Math.floor(l.length / 2)]! : NaN;
  }
}
