#!/usr/bin/env node
// End-to-end test of the operator console (docs/console.md): the real server (`mbl console`),
// the built page (web/dist) in Debian's headless chromium through playwright-core, and a
// Foxglove WebSocket client from npm (@foxglove/ws-protocol with `ws`).
//
//   node web/test/e2e.mjs --mbl PATH_TO_MBL [--chromium /usr/bin/chromium] [--only live,replay,q,learn,foxglove]
//
// Checks: the page loads and frames update; frame-to-screen latency at 10 Hz over >= 100 frames
// (median and p95 printed, fails when the median is >= 100 ms); Manual + arrow keys move the
// robot; a rule defined from selected monitors adds a panel, rule_set and rule_move work, Save
// writes the table file; in replay mode dragging the Graphs bar to a frame shows that frame's
// monitor states and chosen rule (compared with `mbl why --frame N --json`); the Q window draws a
// learned driver's Q-table (`mbl learn`, `--driver learned`); a Foxglove client
// subscribes to /frame and decodes a frame. Issue 26's console items: the rule in control and
// every decision between display frames (17), scrolling to it and to a new rule (18), the Graphs
// window docked below (19), collisions (20), the toolbar's decision (21), no favicon 404 and the
// latency badge off the rule list (22), the true world view beside the map (23), the page's
// ?token passed on to the WebSocket (1). Screenshots go to $MBL_ARTIFACTS or
// build/artifacts/console/. Exits 1 on any failure, 2 on bad arguments, 3 on the overall timeout
// (--timeout S, default 240), 77 (skipped) when chromium, web/node_modules or web/dist is missing;
// the servers are killed on exit.
import { spawn, spawnSync, execFileSync } from "node:child_process";
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const webDir = resolve(here, "..");
const repo = resolve(webDir, "..");
const dist = join(webDir, "dist");

// ---- Arguments -------------------------------------------------------------------------------
const args = process.argv.slice(2);
function arg(name, fallback) {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
}
const mblArg = arg("--mbl", process.env.MBL);
const mbl = mblArg ? resolve(mblArg) : mblArg; // the servers run in a temporary directory
const chromiumPath = arg("--chromium", "/usr/bin/chromium");
const only = arg("--only", "live,replay,q,learn,foxglove").split(",");
const totalTimeoutS = Number(arg("--timeout", "240")); // under ctest's 300 s, to clean up first
const artifacts = resolve(process.env.MBL_ARTIFACTS || join(repo, "build", "artifacts", "console"));

if (!mbl || !existsSync(mbl)) fatal(`--mbl PATH_TO_MBL is required (got '${mbl ?? ""}')`);
// Exit 77 (ctest SKIP_RETURN_CODE) when the page or its test tools are not installed.
if (!existsSync(chromiumPath)) skip(`chromium not found at ${chromiumPath} (--chromium PATH)`);
if (!existsSync(join(webDir, "node_modules"))) skip(`no ${join(webDir, "node_modules")}: run (cd web && npm ci && npm run build)`);
if (!existsSync(join(dist, "index.html"))) skip(`no built page in ${dist}: run (cd web && npm ci && npm run build)`);
const { chromium } = await import("playwright-core");
const { default: wsProtocol } = await import("@foxglove/ws-protocol");
const { default: WebSocket } = await import("ws");
const { FoxgloveClient } = wsProtocol;
mkdirSync(artifacts, { recursive: true });
const tmp = mkdtempSync(join(tmpdir(), "mbl-console-e2e-"));

// ---- Bookkeeping -----------------------------------------------------------------------------
const children = new Set();
let browser = null;
const failures = [];
let checks = 0;

function log(msg) {
  console.log(`[e2e ${new Date().toISOString().slice(11, 23)}] ${msg}`);
}
function ok(what) {
  ++checks;
  log(`ok   ${what}`);
}
function fail(what) {
  ++checks;
  failures.push(what);
  log(`FAIL ${what}`);
}
function check(cond, what, detail = "") {
  if (cond) ok(what);
  else fail(detail ? `${what}: ${detail}` : what);
  return cond;
}
function skip(msg) {
  console.log(`e2e: SKIPPED: ${msg}`);
  process.exit(77);
}
function fatal(msg) {
  console.error(`e2e: ${msg}`);
  process.exit(2);
}
function cleanup() {
  for (const c of children) {
    try {
      c.kill("SIGKILL");
    } catch {
      /* gone */
    }
  }
  children.clear();
  try {
    rmSync(tmp, { recursive: true, force: true });
  } catch {
    /* ignore */
  }
}
process.on("exit", cleanup);
for (const sig of ["SIGINT", "SIGTERM"]) {
  process.on(sig, () => {
    log(`${sig}: stopping`);
    cleanup();
    process.exit(130);
  });
}
const overall = setTimeout(() => {
  log(`FAIL the whole test timed out after ${totalTimeoutS} s`);
  cleanup();
  process.exit(3);
}, totalTimeoutS * 1000);
overall.unref();

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitFor(what, f, timeoutMs = 15000, everyMs = 100) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    try {
      last = await f();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await sleep(everyMs);
  }
  throw new Error(`timed out (${timeoutMs} ms) waiting for ${what}${last instanceof Error ? `: ${last.message}` : ""}`);
}

/** Starts `mbl console ...` on a free port; resolves with {proc, url, port} once it prints its URL. */
function startServer(extra, name) {
  return new Promise((resolvePromise, reject) => {
    const argv = ["console", "--port", "0", "--web-dir", dist, "--exit-after", String(totalTimeoutS + 30), ...extra];
    log(`starting ${mbl} ${argv.join(" ")}`);
    const proc = spawn(mbl, argv, { cwd: tmp, stdio: ["ignore", "pipe", "pipe"] });
    children.add(proc);
    let out = "";
    let err = "";
    const timer = setTimeout(() => reject(new Error(`${name}: no URL printed in 30 s; stdout: ${out} stderr: ${err}`)), 30000);
    proc.stdout.on("data", (d) => {
      out += d;
      const m = /http:\/\/([0-9.]+|localhost):(\d+)\//.exec(out);
      if (m && timer) {
        clearTimeout(timer);
        resolvePromise({ proc, url: `http://127.0.0.1:${m[2]}/`, port: Number(m[2]), stderr: () => err });
      }
    });
    proc.stderr.on("data", (d) => {
      err += d;
      if (err.length > 20000) err = err.slice(-10000);
    });
    proc.on("exit", (code, sig) => {
      children.delete(proc);
      clearTimeout(timer);
      if (code !== 0 && sig !== "SIGTERM" && sig !== "SIGKILL") log(`${name} exited with ${code ?? sig}; stderr: ${err.slice(-2000)}`);
      reject(new Error(`${name} exited (${code ?? sig}) before printing its URL; stderr: ${err.slice(-2000)}`));
    });
  });
}

async function stopServer(server) {
  if (!server || server.proc.exitCode !== null) return;
  const exited = new Promise((r) => server.proc.once("exit", r));
  server.proc.kill("SIGTERM");
  await Promise.race([exited, sleep(5000)]);
  if (server.proc.exitCode === null) server.proc.kill("SIGKILL");
  children.delete(server.proc);
}

let currentPage = null; // for a screenshot when a section fails

async function failureShot() {
  if (currentPage && !currentPage.isClosed()) await shot(currentPage, `FAILED-${section}.png`).catch(() => {});
}
let section = "";

async function openPage(url, name) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 } });
  const page = await context.newPage();
  currentPage = page;
  page.on("pageerror", (e) => fail(`${name}: page error: ${e.message}`));
  page.badResponses = [];
  page.on("response", (r) => {
    if (r.status() >= 400) page.badResponses.push(`${r.status()} ${r.url()}`);
  });
  page.on("console", (m) => {
    if (m.type() !== "error" || /favicon|Failed to load resource/.test(m.text())) return;
    if (m.text().startsWith("render:")) fail(`${name}: the page failed to draw: ${m.text()}`);
    else log(`${name} console error: ${m.text()}`);
  });
  await page.goto(url, { waitUntil: "load", timeout: 20000 });
  return page;
}

async function shot(page, file) {
  const p = join(artifacts, file);
  await page.screenshot({ path: p });
  log(`screenshot ${p}`);
}

const state = (page) => page.evaluate(() => window.mbl.state());
const frame = (page) => page.evaluate(() => window.mbl.frame());

function quantile(sorted, q) {
  if (sorted.length === 0) return NaN;
  const i = Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1));
  return sorted[i];
}

// ---- Live console ----------------------------------------------------------------------------
async function testLive() {
  const rules = join(tmp, "rules.mbt");
  copyFileSync(join(repo, "tables", "navigation.mbt"), rules);
  const server = await startServer(["--rules", rules, "--display-hz", "10"], "live console");
  try {
    const page = await openPage(server.url, "live");
    // The page loads and frames update.
    await waitFor("the page to connect and draw frames", () => page.evaluate(() => window.mblStats.frames >= 3), 20000);
    const f0 = await frame(page);
    await sleep(1000);
    const f1 = await frame(page);
    check(f1 && f0 && f1.frame > f0.frame, "live: frames update", `frame ${f0?.frame} then ${f1?.frame}`);
    const s0 = await state(page);
    check(s0 && s0.mode === "live" && s0.monitors.length > 0 && s0.rules.length > 0, "live: /console state with monitors and rules");
    const panels0 = await page.locator("#rules .rule").count();
    check(panels0 === s0.rules.length, "live: a panel per rule", `${panels0} panels, ${s0.rules.length} rules`);
    const icons = await page.locator("#monitors .mon").count();
    check(icons === s0.monitors.filter((m) => m.kind === "bool").length && icons > 0, "live: an icon per boolean monitor", `${icons} icons`);
    // The icons' green frames follow the frame's bools.
    const mismatch = await page.evaluate(() => {
      const f = window.mbl.frame();
      const bad = [];
      for (const icon of document.querySelectorAll("#monitors .mon")) {
        const slot = Number(icon.dataset.slot);
        if ((f.bools[slot] === "1") !== icon.classList.contains("on")) bad.push(icon.dataset.name);
      }
      return bad;
    });
    check(mismatch.length === 0, "live: monitor icons match the frame's bools", mismatch.join(" "));
    // The spatial map and the camera and edge views are drawn.
    await waitFor("the camera and edge images", () => page.evaluate(() => {
      const lit = (id) => {
        const c = document.getElementById(id);
        const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
        let k = 0;
        for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 60) ++k;
        return k;
      };
      return lit("camera-view") > 500 && lit("edge-view") > 20 && lit("map") > 500;
    }), 15000);
    ok("live: the spatial map, the camera view and the edge view are drawn");
    await shot(page, "live.png");
    await testLiveIssue26(page, server);

    await page.click("#btn-q");
    const shipped = (await page.locator("#q-info").textContent()) ?? "";
    check(shipped.includes("builtin:tables/driver.q") && /\d+ states/.test(shipped), "live: by default the Q window shows the shipped driver table", shipped);
    await page.click("#q-win .close");

    // Frame-to-screen latency at 10 Hz over >= 100 frames.
    const start = await page.evaluate(() => window.mblStats.latency_ms.length);
    await waitFor("100 frames with latency", () => page.evaluate((n) => window.mblStats.latency_ms.length >= n + 100, start), 30000, 250);
    const lat = (await page.evaluate((n) => window.mblStats.latency_ms.slice(n), start)).sort((a, b) => a - b);
    const median = quantile(lat, 0.5);
    const p95 = quantile(lat, 0.95);
    log(`latency over ${lat.length} frames at 10 Hz: median ${median.toFixed(1)} ms, p95 ${p95.toFixed(1)} ms, max ${lat[lat.length - 1].toFixed(1)} ms (target < 100 ms)`);
    check(median < 100, "live: frame-to-screen latency median < 100 ms", `median ${median.toFixed(1)} ms`);

    // Manual + arrow keys move the robot.
    await page.click("#btn-manual");
    await waitFor("manual mode", async () => (await state(page)).manual === true);
    ok("live: Manual button turns manual mode on");
    await page.click("#map"); // focus the page, not the command line
    const before = (await frame(page)).odometry;
    await page.keyboard.down("ArrowUp");
    await page.keyboard.down("ArrowLeft");
    await sleep(1500);
    await page.keyboard.up("ArrowLeft");
    await page.keyboard.up("ArrowUp");
    await sleep(400);
    const after = (await frame(page)).odometry;
    const moved = Math.hypot(after[0] - before[0], after[1] - before[1]);
    const turned = Math.abs(Math.atan2(Math.sin(after[2] - before[2]), Math.cos(after[2] - before[2])));
    check(moved > 0.02 || turned > 0.1, "live: arrow keys in manual mode move the robot (odometry)", `moved ${moved.toFixed(3)} m, turned ${turned.toFixed(3)} rad`);
    log(`odometry ${before.map((x) => x.toFixed(3))} -> ${after.map((x) => x.toFixed(3))}`);
    const echo = await waitFor("the drive feedback", async () => {
      const t = (await page.locator("#echo").textContent()) ?? "";
      return /drive v=/.test(t) ? t : null;
    }, 5000).catch(() => "");
    check(/drive v=/.test(echo), "live: the echo box shows the drive feedback");
    await shot(page, "live-manual.png");

    // Press and hold on the pad: up and to the right is forward and clockwise (omega < 0).
    const pad = await page.locator("#pad").boundingBox();
    await page.mouse.move(pad.x + pad.width * 0.75, pad.y + pad.height * 0.25);
    await page.mouse.down();
    const held = await waitFor("the pad's drive", async () => {
      const d = (await state(page)).drive;
      return d && d.v > 0.05 && d.omega < -0.05 ? d : null;
    }, 5000).catch((e) => e);
    await page.mouse.up();
    check(!(held instanceof Error), "live: pressing the pad up-right drives forward and clockwise", held instanceof Error ? held.message : `v ${held.v}, omega ${held.omega}`);
    await waitFor("the pad's release to stop", async () => {
      const d = (await state(page)).drive;
      return d && d.v === 0 && d.omega === 0;
    }, 5000);
    ok("live: releasing the pad stops");

    // Collisions (26.20): from the start pose (a reset: the robot may stand against a wall by
    // now, where pushing on starts no new contact, or have found the can and stopped), drive
    // straight on by hand up the first aisle into its end wall.
    await page.evaluate(() => window.mbl.send({ cmd: "reset" }));
    await waitFor("the reset run", async () => {
      const f = await frame(page);
      return (await state(page)).finished === false && f && f.t < 1;
    }, 10000);
    const bumps0 = (await frame(page)).collisions;
    if (check(bumps0 && typeof bumps0.walls === "number" && typeof bumps0.objects === "number", "live: frames carry the collision counts", JSON.stringify(bumps0))) {
      const total = (c) => c.walls + c.objects;
      await page.evaluate(() => window.mbl.send({ cmd: "drive", v: 0.5, omega: 0 }));
      // Up to 20 simulated seconds of driving (10 m: every aisle ends sooner). Simulated, not
      // wall time: a sanitizer build on a loaded machine runs the console slower than real time.
      const t0 = (await frame(page)).t;  // simulated s; frames come at 10 Hz, the state only on changes
      const outcome = await waitFor("a collision", async () => {
        const c = await page.evaluate(() => window.mbl.collisions());
        if (c && total(c) > total(bumps0)) return { c };
        return (await frame(page)).t - t0 > 20 ? { c: null } : null;  // 20 s simulated: none
      }, 150000, 50).catch(() => ({ c: null }));
      const bumped = outcome.c;
      const flashed = bumped ? await page.evaluate(() => document.getElementById("map").classList.contains("bump")) : false;
      const badge = (await page.locator("#bumps").textContent()) ?? "";
      await page.evaluate(() => window.mbl.send({ cmd: "drive", v: 0, omega: 0 }));
      const st = await state(page);
      check(Boolean(bumped), "live: driving into a wall by hand counts a collision",
        JSON.stringify({ bumped, manual: st.manual, finished: st.finished, status: st.status, drive: st.drive, time: st.time }));
      check(!bumped || flashed, "live: a collision flashes the map");
      check(!bumped || badge.startsWith(`bumps ${total(bumped)}`), "live: the collision counter shows the count", badge);
      await shot(page, "live-bump.png");
    }

    // An action name on the command line performs it (manual mode).
    await page.fill("#cmd", "CC");
    await page.press("#cmd", "Enter");
    await waitFor("the action's feedback", async () => /action CC/.test((await page.locator("#echo").textContent()) ?? ""));
    ok("live: an action name on the command line performs it");
    await page.click("#btn-manual");
    await waitFor("manual mode off", async () => (await state(page)).manual === false);
    // Pause, 1, Freeze, Record, Write Path, Reset.
    await page.click("#btn-pause");
    await waitFor("paused", async () => (await state(page)).paused === true);
    // (the state arrives before the next animation frame applies it to the buttons)
    check(await waitFor("1 enabled", () => page.locator("#btn-step").isEnabled(), 5000).catch(() => false), "live: Pause pauses and enables 1");
    await page.click("#btn-step");
    await waitFor("the step's feedback", async () => /step: /.test((await page.locator("#echo").textContent()) ?? ""));
    ok("live: 1 steps");
    await page.click("#btn-pause");
    await waitFor("resumed", async () => (await state(page)).paused === false);
    await page.click("#btn-freeze");
    await waitFor("frozen", async () => (await state(page)).frozen === true);
    await sleep(300);
    const fz0 = (await frame(page)).frame;
    await sleep(700);
    const fz1 = (await frame(page)).frame;
    check(fz0 === fz1, "live: Freeze stops the simulation", `frame ${fz0} then ${fz1}`);
    await page.click("#btn-freeze");
    await waitFor("unfrozen", async () => (await state(page)).frozen === false);
    await page.fill("#cmd", "e2e.mcap");
    await page.click("#btn-record");
    await waitFor("recording", async () => (await state(page)).recording === true);
    await waitFor("recorded frames", async () => Number(await page.locator("#recorded").textContent()) > 0, 10000);
    await page.click("#btn-record");
    await waitFor("recording stopped", async () => (await state(page)).recording === false);
    check(existsSync(join(tmp, "e2e.mcap")), "live: Record records to the file named on the command line, with the frame counter");
    await page.fill("#cmd", "e2e-path.svg");
    await page.click("#btn-path");
    await waitFor("the SVG", () => existsSync(join(tmp, "e2e-path.svg")), 10000);
    check(readFileSync(join(tmp, "e2e-path.svg"), "utf8").includes("<svg"), "live: Write Path writes the SVG named on the command line");
    await page.fill("#cmd", "");
    const fr0 = (await frame(page)).frame;
    await page.click("#btn-reset");
    await waitFor("the reset", async () => (await frame(page)).frame < fr0, 10000);
    ok("live: Reset restarts the run");

    // Define a rule from selected monitors (click, shift-click), then save it.
    const names = await page.evaluate(() => [...document.querySelectorAll("#monitors .mon")].slice(0, 2).map((e) => e.dataset.name));
    await page.click(`#monitors .mon[data-name="${names[0]}"]`);
    await page.click(`#monitors .mon[data-name="${names[1]}"]`, { modifiers: ["Shift"] });
    const selected = await page.evaluate(() => window.mbl.selected());
    check(selected.length === 2 && selected.includes(names[0]) && selected.includes(names[1]), "live: click and shift-click select two monitors", selected.join(" "));
    const selFrames = await page.locator("#monitors .mon.sel").count();
    check(selFrames === 2, "live: selected monitors have the black frame", `${selFrames}`);
    await page.fill("#cmd", "~MC 42 7.5; e2e rule");
    await page.press("#cmd", "Enter");
    await waitFor("the new rule panel", async () => (await page.locator("#rules .rule").count()) === panels0 + 1);
    const s1 = await state(page);
    const added = s1.rules[s1.rules.length - 1];
    check(added.action === "MC" && added.level === 42 && added.support.length === 2, "live: ~MC 42 7.5 adds a rule with the selected support", JSON.stringify(added));
    const label = await page.locator("#rules .rule").last().locator(".rule-label").textContent();
    check(/MC 42 \(7\.5\)/.test(label ?? ""), "live: the new panel shows action, level, weight", label ?? "");
    check(s1.unsaved === true, "live: the table is unsaved after the change");
    check(await inRulesView(page, s1.rules.length - 1), "live: the new rule is scrolled into view (26.18)");
    const warns = await page.evaluate(() => {
      const e = new Event("beforeunload", { cancelable: true });
      window.dispatchEvent(e);
      return e.defaultPrevented;
    });
    check(warns, "live: leaving the page warns while the table is unsaved (beforeunload)");
    // A rule with a weight function shows "=" and the computed value.
    const scalar = s1.monitors.find((m) => m.kind === "scalar");
    await page.fill("#cmd", `~SC 7 =${scalar.name}:1@0,5@1000; e2e weight function`);
    await page.press("#cmd", "Enter");
    await waitFor("the weight-function rule", async () => (await page.locator("#rules .rule").count()) === panels0 + 2);
    const wfLabel = await page.locator("#rules .rule").last().locator(".rule-label").textContent();
    check(/^SC 7 \(=[-0-9.]+\)$/.test(wfLabel ?? ""), "live: a weight-function rule shows = and the computed weight", wfLabel ?? "");
    const wfTip = await page.locator("#rules .rule").last().getAttribute("title");
    check((wfTip ?? "").includes(`=${scalar.name}:`) && (wfTip ?? "").includes("e2e weight function"), "live: its tooltip has the comment and the function", wfTip ?? "");
    // rule_set: select the MC panel, type two numbers.
    const mcPanel = () => page.locator(`#rules .rule[data-index="${panels0}"]`);
    await mcPanel().click();
    await page.fill("#cmd", "43 8");
    await page.press("#cmd", "Enter");
    await waitFor("rule_set", async () => {
      const s = await state(page);
      const r = s.rules[panels0];
      return r.level === 43 && /^8(\.0*)?$/.test(r.weight);
    });
    ok("live: LEVEL WEIGHT on the command line sets the selected rule");
    // rule_move: arrow up on the selected panel.
    await mcPanel().click();
    await page.keyboard.press("ArrowUp");
    await waitFor("rule_move", async () => {
      const s = await state(page);
      const r = s.rules[panels0 - 1];
      return r && r.action === "MC" && r.level === 43;
    });
    ok("live: arrow up on a selected panel moves the rule up");
    await shot(page, "live-rule.png");
    // Save writes the table file.
    await page.click("#btn-save");
    await waitFor("saved", async () => (await state(page)).unsaved === false);
    const text = readFileSync(rules, "utf8");
    const line = text.split("\n").find((l) => /^MC\s+43\s+8(\.0*)?\s/.test(l));
    check(Boolean(line) && line.includes(names[0]) && line.includes(names[1]) && line.includes("e2e rule"), "live: Save writes the rule to the table file", line ?? "(no MC 43 8 line)");
    check(text.includes(`=${scalar.name}:1@0,5@1000`), "live: Save writes the weight-function rule too");
    if (line) log(`saved: ${line}`);
    await page.context().close();
  } catch (e) {
    await failureShot();
    throw e;
  } finally {
    await stopServer(server);
  }
}

/** Whether rule panel `index` is wholly inside the rule list's visible area. */
function inRulesView(page, index) {
  return page.evaluate((i) => {
    const box = document.getElementById("rules").getBoundingClientRect();
    const p = document.querySelector(`#rules .rule[data-index="${i}"]`)?.getBoundingClientRect();
    return Boolean(p) && p.top >= box.top - 1 && p.bottom <= box.bottom + 1;
  }, index);
}

function overlaps(a, b) {
  return a && b && a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

/** Issue 26's items 17-23 and 1 on a live console, before the other live checks touch the rules. */
async function testLiveIssue26(page, server) {
  // 22: no favicon request failing, and the latency badge off the rule list.
  check(page.badResponses.length === 0, "live: no HTTP errors while loading the page (favicon)", page.badResponses.join(" "));
  check((await page.locator("link[rel=icon]").count()) === 1, "live: the page has its own icon");
  check(!overlaps(await page.locator("#latency").boundingBox(), await page.locator("#rules").boundingBox()), "live: the latency badge does not cover the rule list");

  // 17: every decision since the previous display frame, and the rule in control.
  const f = await frame(page);
  check(Array.isArray(f.decisions) && typeof f.decisions_dropped === "number" && "in_control" in f, "live: frames carry decisions, decisions_dropped and in_control", Object.keys(f).join(" "));
  const inControl = await waitFor("a rule in control", () => page.evaluate(() => {
    const c = window.mbl.decisions()?.inControl;
    return c && c.rule >= 0 ? c : null;
  }), 20000, 20).catch(() => null);
  if (check(Boolean(inControl), "live: a rule comes into control", JSON.stringify(inControl))) {
    // (all read at once: the rule in control changes often)
    const seen = await page.evaluate(() => {
      const now = window.mbl.decisions()?.inControl?.rule ?? -1;
      const box = document.getElementById("rules").getBoundingClientRect();
      const p = document.querySelector(`#rules .rule[data-index="${now}"]`);
      const r = p?.getBoundingClientRect();
      return {
        now,
        marked: [...document.querySelectorAll("#rules .rule.ctl")].map((e) => Number(e.dataset.index)),
        visible: Boolean(r) && r.top >= box.top - 1 && r.bottom <= box.bottom + 1,
        tag: p?.querySelector(".rule-tag")?.textContent ?? "",
        info: document.getElementById("control-info").textContent ?? "",
      };
    });
    check(seen.marked.length === 1 && seen.marked[0] === seen.now, "live: its panel is marked in control", `marked ${seen.marked}, in control ${seen.now}`);
    check(seen.visible, "live: the rule in control is scrolled into view (26.18)", `rule ${seen.now}`);
    check(/^in control [0-9.]+ s$/.test(seen.tag), "live: the panel says for how long", seen.tag);
    check(seen.info.startsWith(`in control: #${seen.now} `), "live: the status bar names the rule in control", seen.info);
  }
  // Decisions between frames: the log lists them all, marked, and their panels flash.
  const logged0 = await page.evaluate(() => window.mbl.logged());
  const sent = await page.evaluate(async () => {
    let n = 0;
    let last = window.mbl.decisions(); // already logged
    const end = performance.now() + 3000;
    while (performance.now() < end) {
      const d = window.mbl.decisions();
      if (d && d !== last) n += d.entries.length;
      last = d;
      await new Promise((r) => requestAnimationFrame(r));
    }
    return n;
  });
  const between = await page.locator("#decisions div.between").count();
  const logged = (await page.evaluate(() => window.mbl.logged())) - logged0;
  log(`decisions in 3 s: ${sent} received, ${logged} logged, ${between} between frames so far`);
  check(sent > 0 && logged >= sent, "live: the echo box's Decisions tab lists every decision received", `${sent} received, ${logged} logged`);
  const flashes = await page.evaluate(() => Object.values(window.mbl.flashes()).reduce((a, b) => a + b, 0));
  check(between === 0 || flashes > 0, "live: rules chosen between display frames flash", `${between} between, ${flashes} flashes`);
  await page.click("#tab-decisions");
  await shot(page, "live-decisions.png");
  await page.click("#tab-echo");
  // 18: the pin stops the list following the rule in control.
  await page.click("#btn-pin");
  const pinned = await page.evaluate(async () => {
    const box = document.getElementById("rules");
    box.scrollTop = box.scrollHeight;
    const top = box.scrollTop;
    await new Promise((r) => setTimeout(r, 2500));
    return box.scrollTop === top;
  });
  await page.click("#btn-pin");
  check(pinned, "live: Pin stops the rule list scrolling");

  // 21: the toolbar says what was decided; while paused, that it is not executed.
  const dtext = (await page.locator("#decision-info").textContent()) ?? "";
  check(/^decision: (no rule chosen|wait \(#\d+ -\) chosen|#\d+ \S+ chosen)/.test(dtext), "live: the status bar says which decision", dtext);
  await page.click("#btn-pause");
  await waitFor("paused", async () => (await state(page)).paused === true);
  const unexecuted = await waitFor("an unexecuted decision", async () => {
    const t = (await page.locator("#decision-info").textContent()) ?? "";
    return /not executed \(paused\)/.test(t) ? t : null;
  }, 15000, 50).catch(() => null);
  check(Boolean(unexecuted), "live: paused, the shown decision says it is not executed", unexecuted ?? dtext);
  check((await page.locator("#decisions div.unexecuted").count()) > 0, "live: paused, the decision log marks decisions not executed");
  await page.click("#btn-pause");
  await waitFor("resumed", async () => (await state(page)).paused === false);

  // 23: the true world beside the map.
  const s = await state(page);
  const w = s.world;
  if (check(w && Array.isArray(w.walls) && w.walls.length > 0 && Array.isArray(w.objects) && Array.isArray(w.start), "live: the state has the world (walls, objects, start)", JSON.stringify(w)?.slice(0, 200))) {
    await page.click("#btn-world");
    await sleep(400);
    const mapBox = await page.locator("#map").boundingBox();
    const worldBox = await page.locator("#world").boundingBox();
    check(worldBox && mapBox && worldBox.x >= mapBox.x + mapBox.width - 1 && Math.abs(worldBox.y - mapBox.y) < 2, "live: the world view is beside the map", `${JSON.stringify(mapBox)} ${JSON.stringify(worldBox)}`);
    const lit = await page.evaluate(() => {
      const c = document.getElementById("world");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let walls = 0;
      let robot = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (d[i] === 216 && d[i + 1] === 216 && d[i + 2] === 216) ++walls;
        if (d[i] === 255 && d[i + 1] === 255 && d[i + 2] === 255) ++robot;
      }
      return { walls, robot };
    });
    check(lit.walls > 200 && lit.robot > 10, "live: the world view draws the walls and the robot", JSON.stringify(lit));
    await shot(page, "live-world.png");
    await page.click("#btn-world");
  }

  // 19: the Graphs window docks below the views instead of covering them.
  await page.click("#btn-graphs");
  await sleep(300);
  const g = await page.locator("#graphs-win").boundingBox();
  const covered = [];
  for (const id of ["map", "goal-view", "camera-view", "edge-view", "pad", "echo", "rules"]) {
    if (overlaps(g, await page.locator(`#${id}`).boundingBox())) covered.push(id);
  }
  check(await page.evaluate(() => document.getElementById("graphs-win").parentElement.id === "dock"), "live: the Graphs window is docked");
  check(covered.length === 0, "live: the docked Graphs window covers nothing", covered.join(" "));
  await shot(page, "live-graphs-docked.png");
  await page.click("#btn-dock");
  const resize = await page.evaluate(() => getComputedStyle(document.querySelector("#graphs-win .window-body")).resize);
  check(resize === "both", "live: floating, the Graphs window is resizable", resize);
  await page.click("#btn-dock");
  await page.click("#graphs-win .close[data-close]");

  // 1: the page's token goes on to the WebSocket URL.
  const tokenPage = await page.context().newPage();
  const urls = [];
  tokenPage.on("websocket", (ws) => urls.push(ws.url()));
  await tokenPage.goto(`${server.url}?token=e2e-t%26k`, { waitUntil: "load", timeout: 20000 });
  await waitFor("the WebSocket", () => urls.length > 0, 5000).catch(() => null);
  check(urls[0]?.endsWith("/?token=e2e-t%26k"), "live: the page's ?token is passed on to the WebSocket", urls.join(" "));
  await tokenPage.close();
  // A fresh run for the checks that follow (the robot may find the goal and stop otherwise).
  const before = (await frame(page)).frame;
  await page.click("#btn-reset");
  await waitFor("the reset", async () => (await frame(page)).frame < before, 10000);
}

// ---- Replay ----------------------------------------------------------------------------------
async function testReplay() {
  const rec = join(tmp, "rec.mcap");
  log(`recording: ${mbl} run --record ${rec} --time-limit 20`);
  // The run's exit status says whether the robot found the goal (it need not in 20 s).
  const run = spawnSync(mbl, ["run", "--record", rec, "--time-limit", "20"], { cwd: tmp, encoding: "utf8", timeout: 120000 });
  if (!existsSync(rec)) throw new Error(`mbl run --record wrote no recording (exit ${run.status}): ${run.stderr}`);
  log(`mbl run: ${(run.stdout || "").trim().split("\n").pop()} (exit ${run.status})`);
  const server = await startServer(["--replay", rec], "replay console");
  try {
    const page = await openPage(server.url, "replay");
    await waitFor("the replay state", async () => (await state(page))?.mode === "replay", 20000);
    const s = await state(page);
    check(s.frame_count > 10, "replay: the recording's frames are counted", `${s.frame_count}`);
    await page.click("#btn-graphs");
    await waitFor("the timeline", () => page.evaluate((n) => window.mbl.graphs.frameCount === n, s.frame_count), 20000);
    ok("replay: the Graphs window has the timeline");
    await sleep(300);
    // A frame at about 60% of the recording in which a rule was chosen (if any is).
    const target = await page.evaluate((n) => {
      const g = window.mbl.graphs;
      const from = Math.floor(n * 0.6);
      for (let k = 0; k < n; ++k) {
        const i = (from + k) % n;
        if (g.chosenAt(i) >= 0 && i > 0) return i;
      }
      return from;
    }, s.frame_count);
    const box = await page.locator("#graphs").boundingBox();
    const scale = await page.evaluate(() => {
      const c = document.getElementById("graphs");
      return c.getBoundingClientRect().width / c.width;
    });
    const x0 = await page.evaluate(() => window.mbl.graphs.barX(window.mbl.graphs.current));
    const x1 = await page.evaluate((n) => window.mbl.graphs.barX(n), target);
    const y = box.y + 6;
    await page.mouse.move(box.x + x0 * scale, y);
    await page.mouse.down();
    await page.mouse.move(box.x + (x0 + (x1 - x0) / 2) * scale, y, { steps: 5 });
    await page.mouse.move(box.x + x1 * scale, y, { steps: 5 });
    await page.mouse.up();
    await waitFor(`frame ${target} after the drag`, async () => (await frame(page))?.frame === target, 10000);
    ok(`replay: dragging the bar seeks to frame ${target}`);
    await sleep(300);
    const why = JSON.parse(execFileSync(mbl, ["why", rec, "--frame", String(target), "--json"], { cwd: tmp, encoding: "utf8" }));
    const shown = await page.evaluate(() => [...document.querySelectorAll("#monitors .mon.on")].map((e) => e.dataset.name).sort());
    const held = [...why.monitors_held].sort();
    log(`mbl why --frame ${target}: chosen ${why.chosen ? `#${why.chosen.index} ${why.action}` : "none"}, ${held.length} monitors held`);
    check(JSON.stringify(shown) === JSON.stringify(held), "replay: the monitor icons show that frame's states (mbl why)", `page ${shown.join(" ")} | why ${held.join(" ")}`);
    const chosen = await page.evaluate(() => [...document.querySelectorAll("#rules .rule.st-C")].map((e) => Number(e.dataset.index)));
    const want = why.chosen ? [why.chosen.index] : [];
    check(JSON.stringify(chosen) === JSON.stringify(want), "replay: the chosen rule panel is orange (mbl why)", `page ${chosen} | why ${want}`);
    const pose = (await frame(page)).odometry;
    check(pose.every((v, i) => Math.abs(v - why.odometry[i]) < 1e-9), "replay: the frame's odometry matches mbl why");
    await shot(page, "replay-graphs.png");
    // Replay has none of the live fields: in control is derived, no collisions, no world.
    const rf = await frame(page);
    const derived = await page.evaluate(() => window.mbl.decisions()?.inControl ?? null);
    check(rf.in_control === undefined && (rf.interim.kind === "none" ? derived === null : derived?.action === rf.interim.action && derived.derived),
      "replay: the rule in control is derived from the frame's interim goal", `${rf.interim.kind} ${rf.interim.action} -> ${JSON.stringify(derived)}`);
    check(await page.locator("#bumps").isHidden(), "replay: no collision counter");
    await page.click("#btn-world");
    await sleep(300);
    check(!(s.world ?? null) && (await page.locator("#world").isVisible()), "replay: the world view shows the true path only (no world in replay)");
    await page.click("#btn-world");
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press("ArrowRight");
    await waitFor(`frame ${target + 1} after the right arrow`, async () => (await frame(page))?.frame === target + 1, 10000);
    ok("replay: the right arrow steps one frame");
    await page.click("#btn-play");
    await waitFor("playing", async () => (await frame(page))?.frame >= target + 6, 10000);
    await page.click("#btn-play");
    ok("replay: Play plays the recording");
    await page.click("#btn-reset");
    await waitFor("reset to frame 0", async () => (await frame(page))?.frame === 0, 10000);
    ok("replay: Reset goes back to the first recorded frame");
    await page.context().close();
  } catch (e) {
    await failureShot();
    throw e;
  } finally {
    await stopServer(server);
  }
}

// ---- Q window --------------------------------------------------------------------------------
async function testQ() {
  const q = join(tmp, "e2e.q");
  log(`learning a small Q-table: ${mbl} learn --steps 20000 --qtable ${q}`);
  const learn = spawnSync(mbl, ["learn", "--steps", "20000", "--seed", "1", "--qtable", q], { cwd: tmp, encoding: "utf8", timeout: 120000 });
  if (!existsSync(q)) throw new Error(`mbl learn wrote no Q-table (exit ${learn.status}): ${learn.stderr}`);
  const server = await startServer(["--driver", "learned", "--qtable", q], "live console (learned driver)");
  try {
    const page = await openPage(server.url, "q");
    await waitFor("the state", async () => (await state(page))?.mode === "live", 20000);
    const s = await state(page);
    const n = s.qtable?.states?.length ?? 0;
    check(n > 0, "q: the state has the Q-table's states", `${n}`);
    await page.click("#btn-q");
    const info = await page.locator("#q-info").textContent();
    check((info ?? "").includes(`${n} states`), "q: the Q window draws every state", info ?? "");
    // The state cells are drawn: the canvas is not all black.
    const lit = await page.evaluate(() => {
      const c = document.getElementById("q-map");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let k = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 150) ++k;
      return k;
    });
    check(lit > 200, "q: the states are drawn", `${lit} lit pixels`);
    await shot(page, "q-window.png");
    await page.context().close();
  } catch (e) {
    await failureShot();
    throw e;
  } finally {
    await stopServer(server);
  }
}

// ---- Learning mode: the Q window while the robot learns -----------------------------------
async function testLearn() {
  const q = join(tmp, "learned.q");
  const server = await startServer(["--learn", "--speed", "4", "--qtable", q], "learning console");
  try {
    const page = await openPage(server.url, "learn");
    await waitFor("learning steps", async () => ((await state(page))?.qtable?.steps ?? 0) > 0, 30000);
    await waitFor("the robot's current state", async () => (await state(page))?.qtable?.current != null, 30000);
    const s = await state(page);
    check(s.qtable.learning === true && s.rules_file.endsWith("tables/learning.mbt"), "learn: the console runs tables/learning.mbt and learns", s.rules_file);
    await page.click("#btn-q");
    const info = await page.locator("#q-info").textContent();
    check(/learning: \d+ steps/.test(info ?? ""), "learn: the Q window says it is learning", info ?? "");
    // The expected trajectory and the goal are drawn in gold (#ffd700).
    const gold = await page.evaluate(() => {
      const c = document.getElementById("q-map");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let k = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] > 230 && d[i + 1] > 190 && d[i + 1] < 230 && d[i + 2] < 40) ++k;
      return k;
    });
    check(gold > 10, "learn: the goal and the expected trajectory are drawn", `${gold} gold pixels`);
    await page.waitForSelector("#btn-qsave:not([hidden])", { timeout: 10000 });
    await page.click("#btn-qsave");
    await waitFor("saved", async () => ((await state(page))?.echo ?? []).some((l) => l.startsWith("saved the Q-table")), 10000);
    check(readFileSync(q, "utf8").startsWith("mbl-qtable"), "learn: Save Q table writes the learner's table", q);
    await shot(page, "learn-q-window.png");
    await page.context().close();
  } catch (e) {
    await failureShot();
    throw e;
  } finally {
    await stopServer(server);
  }
}

// ---- Foxglove client from npm ----------------------------------------------------------------
async function testFoxglove() {
  const server = await startServer([], "live console (foxglove client)");
  try {
    const url = server.url.replace("http://", "ws://");
    const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
    const result = await new Promise((resolvePromise, reject) => {
      const timer = setTimeout(() => reject(new Error("no /frame message in 15 s")), 15000);
      let info = null;
      const topics = new Map();
      let sub = -1;
      let status = null;
      client.on("serverInfo", (i) => (info = i));
      client.on("status", (s) => (status = s));
      client.on("error", (e) => reject(e));
      client.on("advertise", (channels) => {
        for (const c of channels) topics.set(c.id, c);
        const f = channels.find((c) => c.topic === "/frame");
        if (f && sub < 0) sub = client.subscribe(f.id);
      });
      client.on("message", ({ subscriptionId, timestamp, data }) => {
        if (subscriptionId !== sub) return;
        clearTimeout(timer);
        const text = new TextDecoder().decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
        // A malformed command must get a status reply, not crash the server.
        const ch = client.advertise({ topic: "/command", encoding: "json", schemaName: "mbl.Command" });
        client.sendMessage(ch, new TextEncoder().encode("{not json"));
        setTimeout(() => resolvePromise({ info, topics: [...topics.values()].map((c) => c.topic), timestamp, frame: JSON.parse(text), status }), 1000);
      });
    });
    check(result.info && result.info.capabilities.includes("clientPublish"), "foxglove: serverInfo with clientPublish");
    check(["/frame", "/map", "/camera", "/edges", "/console"].every((t) => result.topics.includes(t)), "foxglove: the console channels are advertised", result.topics.join(" "));
    const f = result.frame;
    check(typeof f.frame === "number" && typeof f.decision?.status === "string" && Array.isArray(f.odometry), "foxglove: FoxgloveClient decodes a /frame message", `frame ${f.frame}`);
    check(typeof result.timestamp === "bigint" && Math.abs(Number(result.timestamp) / 1e9 - f.t) < 1e-6, "foxglove: the message timestamp is the frame's sim time");
    check(result.status && result.status.level === 2, "foxglove: a malformed command gets an error status", JSON.stringify(result.status));
    check(server.proc.exitCode === null, "foxglove: the server survives the malformed command");
    client.close();
  } catch (e) {
    await failureShot();
    throw e;
  } finally {
    await stopServer(server);
  }
}

// ---- Main ------------------------------------------------------------------------------------
const t0 = Date.now();
try {
  browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ["--no-sandbox"] });
  for (const [name, f] of [
    ["live", testLive],
    ["replay", testReplay],
    ["q", testQ],
    ["learn", testLearn],
    ["foxglove", testFoxglove],
  ]) {
    if (!only.includes(name)) continue;
    log(`--- ${name}`);
    section = name;
    currentPage = null;
    try {
      await f();
    } catch (e) {
      fail(`${name}: ${e && e.stack ? e.stack.split("\n").slice(0, 3).join(" | ") : e}`);
    }
  }
} catch (e) {
  fail(`setup: ${e && e.message ? e.message : e}`);
} finally {
  if (browser) await browser.close().catch(() => {});
}
cleanup();
const secs = ((Date.now() - t0) / 1000).toFixed(1);
if (failures.length) {
  console.log(`\nconsole e2e: ${failures.length} of ${checks} checks FAILED in ${secs} s:`);
  for (const f of failures) console.log(`  - ${f}`);
  process.exit(1);
}
console.log(`\nconsole e2e: all ${checks} checks passed in ${secs} s (screenshots in ${artifacts})`);
process.exit(0);
