// Which rule is in control, and what was decided between two display frames (issue 26, 17).
// Display frames go out at most --display-hz times a second while a decision takes one 20 ms
// tick, so most decisions fall between frames: a live server lists them in the frame's
// `decisions` and names the rule `in_control`. Recordings (and older servers) have neither; both
// are then derived from the frames shown: the decision, and the interim goal its action set.
import type { DecisionMsg, Frame } from "./types";

/** A decision as the page shows it: `executed` null when unknown (replay), `shown` when it is the displayed frame's. */
export interface DecisionEntry {
  time: number;
  rule: number;
  action: string;
  executed: boolean | null;
  shown: boolean;
}

export interface Control {
  rule: number; // -1: the rule is not known (replay, the decision was not in a frame shown)
  action: string;
  since: number; // s, simulated
  derived: boolean; // computed by the page, not sent by the server
}

export interface FrameDecisions {
  entries: DecisionEntry[]; // every decision since the previous display frame, oldest first
  dropped: number; // older decisions the server left out
  between: number[]; // rules chosen between display frames (not the displayed decision), once each
  shown: DecisionEntry | null; // the displayed frame's decision (null: no rule chosen)
  inControl: Control | null;
  /** With nothing in control: the last executed decision's rule, whose action has ended (null: none seen). */
  ended: { rule: number; action: string; since: number } | null;
}

/** The same simulated instant (times travel as doubles through JSON). */
const same = (a: number, b: number): boolean => Math.abs(a - b) < 1e-6;

export class ControlTracker {
  // The last executed decision that set an interim goal, to name the rule in control later.
  private last: { rule: number; action: string; time: number } | null = null;
  private lastT = -Infinity;

  reset(): void {
    this.last = null;
    this.lastT = -Infinity;
  }

  /**
   * One display frame. `actions` are the rules' actions by index; `executing` says whether
   * decisions are executed now (live: not paused, not manual; null when unknown, in replay).
   */
  update(frame: Frame, actions: string[], executing: boolean | null): FrameDecisions {
    // A reset or seek back, or (without the server's list) a jump ahead past unseen decisions: forget.
    const jump = frame.t < this.lastT - 1e-9 || (!Array.isArray(frame.decisions) && frame.t - this.lastT > 1);
    if (jump) this.last = null;
    this.lastT = frame.t;
    const d = frame.decision;
    const ig = frame.interim;
    const setNow = ig.kind !== "none" && same(ig.set_time, frame.t) && ig.action === d.action;
    const ownExecuted = setNow ? true : executing;

    let entries: DecisionEntry[];
    if (Array.isArray(frame.decisions)) {
      entries = frame.decisions.map((m: DecisionMsg) => ({ ...m, shown: false }));
    } else {
      entries = []; // replay: only the displayed decision is known
    }
    let shown: DecisionEntry | null = null;
    if (d.chosen >= 0) {
      shown = entries.find((e) => e.rule === d.chosen && same(e.time, frame.t)) ?? null;
      if (!shown) {
        shown = { time: frame.t, rule: d.chosen, action: d.action, executed: ownExecuted, shown: true };
        entries.push(shown);
      }
      shown.shown = true;
    }
    const between: number[] = [];
    for (const e of entries) if (!e.shown && !between.includes(e.rule)) between.push(e.rule);

    // The last executed decision whose action is not the wait rule's (it sets no goal).
    for (const e of entries) {
      if (e.executed !== false && e.action !== "-") {
        this.last = { rule: e.rule, action: e.action, time: e.time };
      }
    }

    let inControl: Control | null = null;
    if (frame.in_control !== undefined) {
      const c = frame.in_control;
      inControl = c && c.running !== false ? { rule: c.rule, action: c.action, since: c.since, derived: false } : null;
    } else if (ig.kind !== "none" && ig.action) {
      // The action that set the pending interim goal is still running: find its rule.
      let rule = -1;
      if (this.last && this.last.action === ig.action && same(this.last.time, ig.set_time)) rule = this.last.rule;
      else if (setNow) rule = d.chosen;
      else {
        const candidates = actions.flatMap((a, i) => (a === ig.action ? [i] : []));
        if (candidates.length === 1) rule = candidates[0]!;
      }
      inControl = { rule, action: ig.action, since: ig.set_time, derived: true };
    }
    let ended: FrameDecisions["ended"] = null;
    if (!inControl) {
      const c = frame.in_control;
      if (c && c.running === false) ended = { rule: c.rule, action: c.action, since: c.since };
      else if (this.last) ended = { rule: this.last.rule, action: this.last.action, since: this.last.time };
    }
    return { entries, dropped: frame.decisions_dropped ?? 0, between, shown, inControl, ended };
  }
}

/** What the toolbar says about the displayed decision (issue 26, 21). */
export function describeDecision(frame: Frame, shown: DecisionEntry | null, mode: { paused: boolean; manual: boolean; replay: boolean }): string {
  const d = frame.decision;
  if (d.chosen < 0) return "no rule chosen (the action continues)";
  const what = d.action === "-" ? `wait (#${d.chosen} -)` : `#${d.chosen} ${d.action}`;
  const executed = shown?.executed ?? (mode.replay ? null : !(mode.paused || mode.manual));
  if (executed === false) return `${what} chosen, not executed (${mode.manual ? "manual" : mode.paused ? "paused" : "not executed"})`;
  return `${what} chosen`;
}

/** One line of the decision log: ▶ the displayed frame's decision, · one between two display frames. */
export function decisionLine(e: DecisionEntry): string {
  const what = e.action === "-" ? `#${e.rule} - (wait)` : `#${e.rule} ${e.action}`;
  return `${e.shown ? "▶" : "·"} ${e.time.toFixed(2).padStart(7)} ${what}${e.executed === false ? " (not executed)" : ""}`;
}

/** The collision counts' growth since the previous frame (0 when unknown or reset). */
export function newCollisions(prev: { walls: number; objects: number } | null, now: { walls: number; objects: number } | undefined): number {
  if (!now || !prev) return 0;
  const d = now.walls - prev.walls + (now.objects - prev.objects);
  return now.walls < prev.walls || now.objects < prev.objects ? 0 : d;
}
