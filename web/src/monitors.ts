// Monitor icons (a green frame when the condition holds, a black outer frame when selected;
// click selects one, shift-click adds or removes) and the scalar monitors with their values.
import { el } from "./dom";
import type { Frame, MonitorInfo } from "./types";

/** A monitor icon: the name in a box; `on` gives the green frame. */
export function monitorIcon(name: string, on: boolean, title?: string): HTMLDivElement {
  const icon = el("div", { class: "mon" + (on ? " on" : ""), title: title ?? name });
  icon.append(el("span", { class: "mon-name", text: name }));
  return icon;
}

export class MonitorPanel {
  private monitors: MonitorInfo[] = [];
  private boolSlots = new Map<string, number>();
  private icons = new Map<string, HTMLDivElement>();
  private scalarCells = new Map<string, HTMLElement>();
  private key = "";
  readonly selected = new Set<string>();
  private lastBools = "";
  private lastClicked: string | null = null;

  constructor(
    private readonly boolBox: HTMLElement,
    private readonly scalarBox: HTMLElement,
  ) {}

  setMonitors(monitors: MonitorInfo[]): void {
    const key = monitors.map((m) => `${m.name}:${m.kind}:${m.slot}`).join(",");
    if (key === this.key) return;
    this.key = key;
    this.monitors = monitors;
    this.boolSlots = new Map(monitors.filter((m) => m.kind === "bool").map((m) => [m.name, m.slot]));
    this.icons.clear();
    this.scalarCells.clear();
    this.boolBox.replaceChildren();
    this.scalarBox.replaceChildren();
    for (const m of monitors) {
      if (m.kind === "bool") {
        const icon = monitorIcon(m.name, false, m.description ? `${m.name}: ${m.description}` : m.name);
        icon.dataset.name = m.name;
        icon.dataset.slot = String(m.slot);
        if (this.selected.has(m.name)) icon.classList.add("sel");
        icon.addEventListener("mousedown", (ev) => {
          ev.preventDefault();
          this.click(m.name, ev.shiftKey);
        });
        this.icons.set(m.name, icon);
        this.boolBox.append(icon);
      } else {
        const value = el("span", { class: "scalar-value", text: "-" });
        const row = el("div", { class: "scalar", title: m.description ?? m.name }, [
          el("span", { class: "scalar-name", text: m.name }),
          value,
          el("span", { class: "scalar-unit", text: m.unit ?? "" }),
        ]);
        row.dataset.name = m.name;
        this.scalarCells.set(m.name, value);
        this.scalarBox.append(row);
      }
    }
    for (const name of [...this.selected]) if (!this.icons.has(name)) this.selected.delete(name);
    this.lastBools = "";
  }

  private click(name: string, shift: boolean): void {
    if (shift) {
      if (this.selected.has(name)) this.selected.delete(name);
      else this.selected.add(name);
    } else if (this.selected.size === 1 && this.selected.has(name) && this.lastClicked === name) {
      this.selected.clear();
    } else {
      this.selected.clear();
      this.selected.add(name);
    }
    this.lastClicked = name;
    for (const [n, icon] of this.icons) icon.classList.toggle("sel", this.selected.has(n));
  }

  clearSelection(): void {
    this.selected.clear();
    for (const icon of this.icons.values()) icon.classList.remove("sel");
  }

  /** The current state of a boolean monitor in the frame, or undefined when unknown. */
  state(frame: Frame | null, name: string): boolean | undefined {
    if (!frame) return undefined;
    const slot = this.boolSlots.get(name);
    if (slot === undefined) return undefined;
    const c = frame.bools[slot];
    return c === undefined ? undefined : c === "1";
  }

  /** The selected monitors in their current states: the support of a rule being defined. */
  selectedSupport(frame: Frame | null): { name: string; value: boolean }[] {
    const out: { name: string; value: boolean }[] = [];
    for (const m of this.monitors) {
      if (m.kind !== "bool" || !this.selected.has(m.name)) continue;
      out.push({ name: m.name, value: this.state(frame, m.name) ?? false });
    }
    return out;
  }

  scalarValue(frame: Frame | null, name: string): number | null {
    if (!frame) return null;
    const m = this.monitors.find((x) => x.name === name && x.kind === "scalar");
    if (!m) return null;
    const v = frame.scalars[m.slot];
    return v === undefined ? null : v;
  }

  update(frame: Frame): void {
    if (frame.bools !== this.lastBools) {
      this.lastBools = frame.bools;
      for (const m of this.monitors) {
        if (m.kind !== "bool") continue;
        this.icons.get(m.name)?.classList.toggle("on", frame.bools[m.slot] === "1");
      }
    }
    for (const m of this.monitors) {
      if (m.kind !== "scalar") continue;
      const cell = this.scalarCells.get(m.name);
      if (!cell) continue;
      const v = frame.scalars[m.slot];
      const text = v === null || v === undefined ? "-" : formatScalar(v);
      if (cell.textContent !== text) cell.textContent = text;
    }
  }
}

export function formatScalar(v: number): string {
  if (Number.isInteger(v)) return String(v);
  const a = Math.abs(v);
  return a >= 100 ? v.toFixed(0) : a >= 1 ? v.toFixed(2) : v.toFixed(3);
}
