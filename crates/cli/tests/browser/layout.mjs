// Loads a forcechain report page in the system's headless Chromium, as a reader would
// see it, at each width given, and checks its layout:
//   - every figure (each <figure>, and any plot <svg> or <img> outside one) has loaded
//     (images: complete with a natural width), none extends past the page's width, and
//     the page does not scroll sideways;
//   - no two figures' boxes intersect;
//   - each plot's legend lies inside its plot, each plot inside its figure;
//   - text drawn into a map image (data-font-px: its smallest font, in image pixels) is
//     shown at least MIN_TEXT_PX pixels high.
// Usage: node layout.mjs PAGE WIDTH [WIDTH…]   (exit 0: every check passed; 1: a check
// failed, each failure on its own line; 2: the browser or page could not be used).
// The browser is /usr/bin/chromium or $CHROMIUM; nothing is downloaded.
import { chromium } from "playwright-core";
import { existsSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";

const MIN_TEXT_PX = 10;

const [page_path, ...widths] = process.argv.slice(2);
if (!page_path || widths.length === 0 || widths.some((w) => !(Number(w) > 0))) {
  console.error("usage: node layout.mjs PAGE WIDTH [WIDTH…]");
  process.exit(2);
}
const executablePath =
  process.env.CHROMIUM ||
  ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"].find(existsSync);
if (!executablePath) {
  console.error("no Chromium found: install it (Debian: apt-get install chromium)");
  process.exit(2);
}

// The checks, run inside the page; returns a list of failures.
function check(minText) {
  const fail = [];
  const W = document.documentElement.clientWidth;
  const name = (el) => {
    const cap = el.querySelector && el.querySelector("figcaption, text");
    const t = (el.getAttribute("alt") || el.getAttribute("aria-label") || (cap && cap.textContent) || el.tagName).trim();
    return `${el.tagName.toLowerCase()} "${t.slice(0, 60)}"`;
  };
  const inFigure = (el) => el.closest("figure") !== null;
  // an element drawn inside a plot (an <svg> or <img> within an <svg>)
  const nested = (el) => el.parentElement !== null && el.parentElement.closest("svg") !== null;
  const figures = [
    ...document.querySelectorAll("figure"),
    ...[...document.querySelectorAll("svg, img")].filter((e) => !inFigure(e) && !nested(e)),
  ];
  if (figures.length === 0) fail.push("no figures on the page");
  if (document.documentElement.scrollWidth > W + 1) {
    fail.push(`the page scrolls sideways: ${document.documentElement.scrollWidth} px wide in a ${W} px window`);
  }
  // a figure's box: its own, grown to hold whatever it draws (a plot wider than its cell
  // covers its neighbour even when the cells themselves do not intersect)
  const drawn = (f) => [f, ...f.querySelectorAll("svg, img")].filter((e) => e === f || !nested(e));
  const boxes = figures.map((f) => {
    const rs = drawn(f).map((e) => e.getBoundingClientRect());
    const b = { left: Math.min(...rs.map((r) => r.left)), right: Math.max(...rs.map((r) => r.right)),
      top: Math.min(...rs.map((r) => r.top)), bottom: Math.max(...rs.map((r) => r.bottom)) };
    b.width = b.right - b.left; b.height = b.bottom - b.top;
    return [f, b];
  });
  for (const [f, b] of boxes) {
    if (b.width === 0 || b.height === 0) fail.push(`${name(f)} has no size`);
    if (b.right > W + 1 || b.left < -1) {
      fail.push(`${name(f)} extends past the page width (${b.left.toFixed(0)}…${b.right.toFixed(0)} px of ${W})`);
    }
  }
  for (let i = 0; i < boxes.length; i++) {
    for (let j = i + 1; j < boxes.length; j++) {
      const [a, p] = boxes[i], [c, q] = boxes[j];
      if (a.contains(c) || c.contains(a)) continue;
      const w = Math.min(p.right, q.right) - Math.max(p.left, q.left);
      const h = Math.min(p.bottom, q.bottom) - Math.max(p.top, q.top);
      if (w > 1 && h > 1) fail.push(`${name(a)} and ${name(c)} overlap by ${w.toFixed(0)} × ${h.toFixed(0)} px`);
    }
  }
  const inside = (p, q) => p.left >= q.left - 1 && p.right <= q.right + 1 && p.top >= q.top - 1 && p.bottom <= q.bottom + 1;
  for (const f of document.querySelectorAll("figure")) {
    const fb = f.getBoundingClientRect();
    for (const e of f.querySelectorAll("svg, img")) {
      if (nested(e)) continue;
      if (!inside(e.getBoundingClientRect(), fb)) fail.push(`${name(e)} spills out of its figure ${name(f)}`);
    }
  }
  for (const svg of document.querySelectorAll("svg")) {
    const sb = svg.getBoundingClientRect();
    for (const g of svg.querySelectorAll(".legend")) {
      if (!inside(g.getBoundingClientRect(), sb)) fail.push(`the legend of ${name(svg)} lies outside its plot`);
    }
  }
  for (const img of document.images) {
    if (!(img.complete && img.naturalWidth > 0)) fail.push(`image "${img.alt}" did not load`);
    const px = Number(img.dataset.fontPx);
    if (px > 0 && img.naturalWidth > 0) {
      const shown = (px * img.getBoundingClientRect().width) / img.naturalWidth;
      if (shown < minText) fail.push(`the text of "${img.alt}" is shown ${shown.toFixed(1)} px high (at least ${minText})`);
    }
  }
  return fail;
}

let browser;
try {
  browser = await chromium.launch({
    executablePath,
    args: [
      "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
    ],
  });
} catch (e) {
  console.error(`cannot start ${executablePath}: ${e.message}`);
  process.exit(2);
}
let failures = 0;
try {
  const page = await browser.newPage();
  for (const w of widths.map(Number)) {
    await page.setViewportSize({ width: w, height: 1000 });
    await page.goto(pathToFileURL(resolve(page_path)).href, { waitUntil: "load" });
    const fail = await page.evaluate(check, MIN_TEXT_PX);
    for (const f of fail) console.log(`${w} px: ${f}`);
    failures += fail.length;
    if (fail.length === 0) console.log(`${w} px: layout ok`);
  }
} catch (e) {
  console.error(`cannot check ${page_path}: ${e.message}`);
  await browser.close();
  process.exit(2);
}
await browser.close();
process.exit(failures > 0 ? 1 : 0);
