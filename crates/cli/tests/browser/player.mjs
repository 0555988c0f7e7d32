// Loads an evolve frame player (OUT/player.html) in the system's headless Chromium, as a
// person would use it, and checks it:
//   - the network canvas and the force curve are on the page, inside its width, and the
//     page does not scroll sideways;
//   - the first frame is drawn (the canvas has coloured pixels) and labelled;
//   - dragging the slider to the last frame redraws the network, relabels it, and moves
//     the curve's cursor to the right;
//   - "play" advances the frames.
// Usage: node player.mjs PAGE FRAMES   (exit 0: every check passed; 1: a check failed,
// each failure on its own line; 2: the browser or page could not be used).
import { chromium } from "playwright-core";
import { existsSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

const [page_path, frames] = process.argv.slice(2);
if (!page_path || !(Number(frames) > 1)) {
  console.error("usage: node player.mjs PAGE FRAMES");
  process.exit(2);
}
const executablePath =
  process.env.CHROMIUM ||
  ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"].find(existsSync);
if (!executablePath) {
  console.error("no Chromium found: install it (Debian: apt-get install chromium)");
  process.exit(2);
}
let browser;
try {
  browser = await chromium.launch({
    executablePath,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
} catch (e) {
  console.error(`cannot start ${executablePath}: ${e.message}`);
  process.exit(2);
}
const fail = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto(pathToFileURL(resolve(page_path)).href);
  await page.waitForLoadState("load");
  const state = () => page.evaluate(() => {
    const c = document.getElementById("network");
    const g = c.getContext("2d");
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let coloured = 0, hash = 0;
    for (let k = 0; k < d.length; k += 4) {
      if (d[k] < 250 || d[k + 1] < 250 || d[k + 2] < 250) coloured++;
      hash = (hash * 31 + d[k] + 7 * d[k + 1]) % 1000000007;
    }
    const box = (id) => document.getElementById(id).getBoundingClientRect();
    return {
      coloured, hash,
      label: document.getElementById("label").textContent,
      cursor: Number(document.getElementById("cursor").getAttribute("x1")),
      max: Number(document.getElementById("frame").max),
      canvas: box("network"), curve: box("curve"),
      width: document.documentElement.clientWidth,
      scroll: document.documentElement.scrollWidth,
    };
  });
  const a = await state();
  if (errors.length) fail.push(`script errors: ${errors.join("; ")}`);
  if (a.max !== Number(frames) - 1) fail.push(`the slider has ${a.max + 1} frames, expected ${frames}`);
  if (a.scroll > a.width + 1) fail.push(`the page scrolls sideways (${a.scroll} > ${a.width})`);
  for (const [n, b] of [["network", a.canvas], ["curve", a.curve]]) {
    if (!(b.width > 100 && b.height > 40)) fail.push(`the ${n} is ${b.width}×${b.height} px`);
    if (b.right > a.width + 1) fail.push(`the ${n} extends past the page`);
  }
  if (!a.label.startsWith("frame 1 of")) fail.push(`the first frame is labelled "${a.label}"`);
  // drag to the last frame
  await page.$eval("#frame", (el) => {
    el.value = el.max;
    el.dispatchEvent(new Event("input"));
  });
  const b = await state();
  if (!b.label.startsWith(`frame ${frames} of ${frames}`)) fail.push(`the last frame is labelled "${b.label}"`);
  if (!(b.cursor > a.cursor)) fail.push(`the cursor did not move right (${a.cursor} → ${b.cursor})`);
  if (b.coloured === 0) fail.push("the last frame draws no contact");
  if (b.hash === a.hash) fail.push("the network did not change between the first and last frame");
  // play from the start
  await page.$eval("#frame", (el) => { el.value = 0; el.dispatchEvent(new Event("input")); });
  await page.click("#play");
  await page.waitForTimeout(600);
  await page.click("#play");
  const c = await state();
  if (c.label.startsWith("frame 1 of")) fail.push("play did not advance the frames");
  console.log(`first: ${a.label}; last: ${b.label}; played to: ${c.label}`);
} catch (e) {
  console.error(`the page could not be used: ${e.message}`);
  await browser.close();
  process.exit(2);
}
await browser.close();
for (const f of fail) console.log(`FAIL ${f}`);
process.exit(fail.length ? 1 : 0);
