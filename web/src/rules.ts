// The behaviour rule table: one panel per rule with its support as monitor icons, the action,
// the level and the weight ("=" and the computed value for a weight function; the tooltip has the
// comment and the rule text). The status square is light blue when applicable, dark blue when
// competing and orange when chosen; competing rules show their probability as a yellow bar over a
// grey one. Click a panel to select it; the arrow keys move it (rule_move).
// The rule in control (its action still running) has a green edge and says since when; a rule
// chosen between two display frames flashes (most decisions are: issue 26, 17). The list
// scrolls the rule in control into view unless pinned or the operator just used the list, and a
// newly added rule into view (18).
import type { Control } from "./control";
import { el } from "./dom";
import { formatScalar, monitorIcon } from "./monitors";
import type { Frame, RuleInfo } from "./types";

const FLASH_MS = 900;
const HANDS_OFF_MS = 4000; // no automatic scrolling this long after the operator used the list

/** Scrolls `box` so that `child` is visible, centred when it was out of sight. */
export function scrollIntoBox(box: HTMLElement, child: HTMLElement): void {
  const b = box.getBoundingClientRect();
  const c = child.getBoundingClientRect();
  if (c.top >= b.top && c.bottom <= b.bottom) return;
  box.scrollTop += c.top - b.top - Math.max(0, (b.height - c.height) / 2);
}

export const STATUS_CLASS: Record<string, string> = {
  n: "st-n",
  z: "st-z",
  a: "st-a",
  c: "st-c",
  C: "st-C",
};

interface Panel {
  root: HTMLDivElement;
  terms: { icon: HTMLDivElement; name: string; value: boolean }[];
  label: HTMLSpanElement;
  tag: HTMLSpanElement;
  bar: HTMLDivElement;
  fill: HTMLDivElement;
  rule: RuleInfo;
}

/** Piecewise-linear weight function `=SCALAR:w@v,w@v,...` at a scalar value (constant beyond the ends). */
export function evalWeightFunction(text: string, value: number | null): number | null {
  const m = /^=([^:]+):(.+)$/.exec(text.trim());
  if (!m || value === null) return null;
  const pts = m[2]!
    .split(",")
    .map((p) => p.split("@").map(Number))
    .filter((p) => p.length === 2 && p.every(Number.isFinite))
    .map((p) => ({ w: p[0]!, v: p[1]! }))
    .sort((a, b) => a.v - b.v);
  if (pts.length === 0) return null;
  if (value <= pts[0]!.v) return pts[0]!.w;
  for (let i = 1; i < pts.length; ++i) {
    const a = pts[i - 1]!;
    const b = pts[i]!;
    if (value <= b.v) return b.v === a.v ? b.w : a.w + ((b.w - a.w) * (value - a.v)) / (b.v - a.v);
  }
  return pts[pts.length - 1]!.w;
}

export function weightScalarName(text: string): string | null {
  const m = /^=([^:]+):/.exec(text.trim());
  return m ? m[1]!.trim() : null;
}

export class RuleTable {
  private panels: Panel[] = [];
  private key = "";
  selected: number | null = null;
  /** False: pinned, the list does not follow the rule in control. */
  follow = true;
  private control: Control | null = null;
  private scrolledTo = -1; // the rule in control last scrolled to
  private touched = -Infinity; // when the operator last used the list (performance.now())
  private flashTimers = new Map<HTMLElement, ReturnType<typeof setTimeout>>();
  /** Flashes per rule index (for the tests). */
  readonly flashes = new Map<number, number>();

  constructor(
    private readonly box: HTMLElement,
    private readonly onMove: (index: number, delta: number) => void,
    private readonly scalarValue: (name: string) => number | null,
    private readonly monitorState: (name: string) => boolean | undefined = () => undefined,
  ) {
    box.tabIndex = 0;
    for (const ev of ["wheel", "mousedown", "keydown", "touchstart"]) {
      box.addEventListener(ev, () => (this.touched = performance.now()), { passive: true });
    }
    box.addEventListener("keydown", (ev) => {
      if (this.selected === null) return;
      if (ev.key === "ArrowUp" || ev.key === "ArrowDown") {
        ev.preventDefault();
        ev.stopPropagation();
        const delta = ev.key === "ArrowUp" ? -1 : 1;
        const target = this.selected + delta;
        if (target < 0 || target >= this.panels.length) return;
        this.onMove(this.selected, delta);
        this.select(target);
      } else if (ev.key === "Escape") {
        this.select(null);
      }
    });
  }

  setRules(rules: RuleInfo[]): void {
    const key = JSON.stringify(rules);
    if (key === this.key) return;
    this.key = key;
    // A rule whose text was not there before is new (rule_add): scroll it into view.
    const before = new Set(this.panels.map((p) => p.rule.text));
    const fresh = this.panels.length > 0 ? rules.find((r) => !before.has(r.text)) : undefined;
    this.panels = [];
    this.box.replaceChildren();
    for (const rule of rules) {
      const label = el("span", { class: "rule-label" });
      const tag = el("span", { class: "rule-tag" });
      const fill = el("div", { class: "prob-fill" });
      const bar = el("div", { class: "prob-bar" }, [fill]);
      const support = el("div", { class: "rule-support" });
      const terms: Panel["terms"] = [];
      for (const s of rule.support) {
        const icon = monitorIcon((s.value ? "" : "!") + s.name, s.value, `${s.name} ${s.value ? "holds" : "does not hold"}`);
        icon.classList.add("small");
        support.append(icon);
        terms.push({ icon, name: s.name, value: s.value });
      }
      const square = el("div", { class: "rule-square" });
      const tip = [`#${rule.index}${rule.line ? ` (line ${rule.line})` : ""}: ${rule.text}`, rule.comment].filter((x) => x).join("\n");
      const root = el("div", { class: "rule st-n", title: tip }, [
        square,
        el("div", { class: "rule-body" }, [el("div", { class: "rule-head" }, [label, bar, tag]), support]),
      ]);
      root.dataset.index = String(rule.index);
      root.addEventListener("mousedown", () => {
        this.select(rule.index);
        this.box.focus();
      });
      this.box.append(root);
      this.panels.push({ root, terms, label, tag, bar, fill, rule });
      this.setLabel(this.panels[this.panels.length - 1]!, null);
    }
    if (this.selected !== null && this.selected >= rules.length) this.selected = null;
    this.select(this.selected);
    this.setControl(this.control, null);
    if (fresh) {
      const p = this.panels[fresh.index];
      if (p) {
        scrollIntoBox(this.box, p.root);
        this.flash([fresh.index]);
        this.touched = performance.now(); // keep it in view a while before following again
      }
    }
  }

  select(index: number | null): void {
    this.selected = index;
    for (const p of this.panels) p.root.classList.toggle("sel", p.rule.index === index);
    const p = index !== null ? this.panels[index] : undefined;
    if (p) scrollIntoBox(this.box, p.root);
  }

  /** The rules' actions by index. */
  actions(): string[] {
    return this.panels.map((p) => p.rule.action);
  }

  /** Marks the rule in control (null: none) and says for how long at simulated time `t`. */
  setControl(c: Control | null, t: number | null): void {
    this.control = c;
    for (let i = 0; i < this.panels.length; ++i) {
      const p = this.panels[i]!;
      const on = c !== null && c.rule === i;
      p.root.classList.toggle("ctl", on);
      const text = on ? `in control${t !== null ? ` ${Math.max(0, t - c.since).toFixed(1)} s` : ""}` : "";
      if (p.tag.textContent !== text) p.tag.textContent = text;
    }
    const rule = c?.rule ?? -1;
    if (rule !== this.scrolledTo && rule >= 0 && this.follow && performance.now() - this.touched > HANDS_OFF_MS) {
      const p = this.panels[rule];
      if (p) scrollIntoBox(this.box, p.root);
    }
    this.scrolledTo = rule;
  }

  /** Scrolls to the rule in control now (the in-control label's click). */
  showControl(): void {
    const p = this.control ? this.panels[this.control.rule] : undefined;
    if (p) scrollIntoBox(this.box, p.root);
  }

  /** Flashes the panels of rules chosen between display frames. */
  flash(rules: number[]): void {
    for (const r of rules) {
      const p = this.panels[r];
      if (!p) continue;
      this.flashes.set(r, (this.flashes.get(r) ?? 0) + 1);
      const root = p.root;
      root.classList.add("flash");
      clearTimeout(this.flashTimers.get(root));
      this.flashTimers.set(root, setTimeout(() => root.classList.remove("flash"), FLASH_MS));
    }
  }

  private setLabel(p: Panel, weight: number | null): void {
    const w = p.rule.weight.trim();
    let text: string;
    if (w.startsWith("=")) {
      let value = weight;
      if (value === null) {
        const name = weightScalarName(w);
        value = evalWeightFunction(w, name ? this.scalarValue(name) : null);
      }
      text = `${p.rule.action} ${p.rule.level} (=${value === null ? "?" : formatScalar(value)})`;
    } else {
      text = `${p.rule.action} ${p.rule.level} (${w})`;
    }
    if (p.label.textContent !== text) p.label.textContent = text;
  }

  update(frame: Frame): void {
    const status = frame.decision.status;
    const weights = new Map<number, [number, number]>();
    for (const [r, w, prob] of frame.decision.weights) weights.set(r, [w, prob]);
    for (let i = 0; i < this.panels.length; ++i) {
      const p = this.panels[i]!;
      const letter = status[i] ?? "n";
      const root = p.root.classList;
      for (const c of Object.values(STATUS_CLASS)) root.toggle(c, c === (STATUS_CLASS[letter] ?? "st-n"));
      root.toggle("sel", this.selected === i);
      const wp = weights.get(i);
      this.setLabel(p, wp ? wp[0] : null);
      const competing = letter === "c" || letter === "C";
      const prob = competing && wp ? wp[1] : 0;
      p.bar.style.visibility = competing ? "visible" : "hidden";
      p.fill.style.width = `${Math.round(prob * 100)}%`;
      // Support terms the current monitor states do not match are dimmed.
      for (const t of p.terms) {
        const now = this.monitorState(t.name);
        t.icon.classList.toggle("unmet", now !== undefined && now !== t.value);
      }
    }
  }
}
