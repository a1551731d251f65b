// The echo box's Decisions tab: one line per decision, every one the server listed (the wait
// rule's and unexecuted ones too), those made between two display frames marked (issue 26, 17):
// ▶ the displayed frame's decision, · one between frames (brown), not executed ones grey.
import { decisionLine, type FrameDecisions } from "./control";
import { el } from "./dom";

const KEEP = 400; // lines

export class DecisionLog {
  count = 0; // decisions logged since the page loaded

  private atEnd = true; // follows new lines unless the operator scrolled back

  constructor(private readonly box: HTMLElement) {
    box.addEventListener("scroll", () => {
      this.atEnd = box.scrollTop + box.clientHeight >= box.scrollHeight - 4;
    });
  }

  add(fd: FrameDecisions): void {
    if (fd.entries.length === 0 && fd.dropped === 0) return;
    if (fd.dropped > 0) this.line(`… ${fd.dropped} earlier decisions not sent`, "dropped");
    for (const e of fd.entries) {
      const cls = [e.shown ? "" : "between", e.executed === false ? "unexecuted" : ""].filter((x) => x).join(" ");
      this.line(decisionLine(e), cls);
      ++this.count;
    }
    while (this.box.childElementCount > KEEP) this.box.firstElementChild?.remove();
    if (this.atEnd) this.box.scrollTop = this.box.scrollHeight;
  }

  /** A separator (reset, seek). */
  note(text: string): void {
    this.line(text, "dropped");
  }

  private line(text: string, cls: string): void {
    this.box.append(el("div", { class: cls, text }));
  }
}
