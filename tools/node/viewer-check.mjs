// Opens a `swarm view` page in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core), moves the time slider to the end of a phase, takes a screenshot and checks
// that the WebGL canvas drew the swarm and that the page reports the agent count. usage
//   node viewer-check.mjs PAGE.html SHOT.png --agents N [--phase NAME] [--chromium PATH]
// Exits 1 naming the failed check; prints one JSON line of what it measured. Any request the
// page makes other than file:, blob: and data: URLs fails the check (the page needs no network).
import { chromium } from "playwright-core";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
const [page, shot] = args;
const opt = (n) => { const i = args.indexOf(n); return i >= 0 ? args[i + 1] : undefined; };
const agents = Number(opt("--agents"));
const phaseName = opt("--phase");
const exe = opt("--chromium") ?? "/usr/bin/chromium";
const fail = (m) => { console.error(`viewer-check: ${page}: ${m}`); process.exitCode = 1; throw new Error(m); };

const profile = mkdtempSync(join(tmpdir(), "swarm-view-chromium-"));
let ctx;
try {
  ctx = await chromium.launchPersistentContext(profile, {
    executablePath: exe,
    headless: true,
    viewport: { width: 1100, height: 720 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
  const p = ctx.pages()[0] ?? (await ctx.newPage());
  const network = [];
  await p.route("**/*", (route) => {
    const u = route.request().url();
    if (/^(file|blob|data):/.test(u)) return route.continue();
    network.push(u);
    return route.abort();
  });
  const errors = [];
  p.on("pageerror", (e) => errors.push(e.message));
  await p.goto(pathToFileURL(resolve(page)).href);
  await p.waitForFunction(() => window.swarmView && (window.swarmView.ready || window.swarmView.error),
    null, { timeout: 90000 });
  const err = await p.evaluate(() => window.swarmView.error);
  if (err) fail(`the page failed: ${err}`);
  const shown = Number((await p.textContent("#agents")).trim());
  if (shown !== agents) fail(`the page reports ${shown} agents, expected ${agents}`);
  const phases = await p.evaluate(() => window.swarmView.phases.map((x) => ({ name: x.name, t_end: x.t_end })));
  const phase = phaseName ? phases.find((x) => x.name === phaseName) : phases[0];
  if (!phase) fail(`no phase ${phaseName}`);
  // Move the slider as a user would: set its value, fire 'input'.
  const target = await p.evaluate((t) => window.swarmView.frameAt(t - 1e-6), phase.t_end);
  await p.evaluate((f) => {
    const s = document.getElementById("slider");
    s.value = String(f);
    s.dispatchEvent(new Event("input", { bubbles: true }));
  }, target);
  const state = await p.evaluate(() => ({ frame: window.swarmView.frame, time: window.swarmView.time,
    phase: window.swarmView.phase, renders: window.swarmView.renders, label: document.getElementById("time").textContent }));
  if (state.frame !== target) fail(`slider moved to frame ${state.frame}, expected ${target}`);
  await p.waitForTimeout(300);
  await p.screenshot({ path: shot });
  // Pixels of the WebGL canvas (preserveDrawingBuffer): share that is not the white background,
  // and strongly coloured pixels (the agents' spheres and trails).
  const px = await p.evaluate(() => {
    const c = document.querySelector("#stage canvas");
    const o = document.createElement("canvas");
    o.width = c.width; o.height = c.height;
    const g = o.getContext("2d");
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, o.width, o.height).data;
    let drawn = 0, coloured = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], gg = d[i + 1], b = d[i + 2];
      if (r < 245 || gg < 245 || b < 245) ++drawn;
      if (Math.max(r, gg, b) - Math.min(r, gg, b) > 60) ++coloured;
    }
    return { width: o.width, height: o.height, drawn, coloured };
  });
  const total = px.width * px.height;
  if (px.drawn < total * 0.005) fail(`the canvas is blank (${px.drawn} of ${total} pixels drawn)`);
  if (px.coloured < 50) fail(`no agent drawn (${px.coloured} coloured pixels)`);
  if (network.length) fail(`the page tried the network: ${network.join(", ")}`);
  if (errors.length) fail(`page errors: ${errors.join("; ")}`);
  console.log(JSON.stringify({ page, shot, agents: shown, phase: phase.name, t_end: phase.t_end,
    frame: state.frame, time: state.time, label: state.label, renders: state.renders, ...px }));
} finally {
  if (ctx) await ctx.close();
  rmSync(profile, { recursive: true, force: true });
}
