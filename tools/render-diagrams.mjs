// Draws every .mmd file under a folder with the real Mermaid, in Debian's chromium, and
// measures every diagram there as chromium lays it out: the .mmd files' and the .svg files
// found in the folder (Graphviz's), in one browser, a page per core.
//
//   node tools/render-diagrams.mjs FOLDER
//
// Beside each NAME.mmd it writes NAME.svg and NAME.boxes.json (where each state, composite
// and region landed) or NAME.error.txt (Mermaid's message); beside each diagram (NAME.svg)
// NAME.geometry.json: in page pixels, with the diagram drawn at its own size at the page's
// top left, the box of every edge label, the line of every edge (points along its path and
// arrowhead), the box of every node and of every frame (a cluster: machine, composite,
// region, legend).  tests/renderers.py reads them.
//
// Mermaid is drawn mermaid-cli's way (the Mermaid that @mermaid-js/mermaid-cli depends on,
// initialised as mmdc does, with the ELK layout it registers, in a headless chromium
// launched with puppeteer-config.json), but each page draws many diagrams in turn, as a
// Markdown page with many diagrams does: loading Mermaid for each one costs ~1 s, a
// diagram ~0.15 s.  A diagram that asks for ELK (``layout: elk``) gets it, as from mmdc.
//
// The page may fetch nothing but itself and ELK's files (served from tools/node_modules):
// every other request is aborted and reported, and so is every console error, in the
// diagram's error file.
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import url from "node:url";
import { createRequire } from "node:module";
import puppeteer from "puppeteer";

const here = path.dirname(url.fileURLToPath(import.meta.url));
const config = JSON.parse(fs.readFileSync(path.join(here, "puppeteer-config.json"), "utf-8"));
// the bundle without imports: it needs no file server or interception to load.  package.json
// pins this Mermaid to the version mermaid-cli uses, so that npm installs it once.
const mermaidPackage = createRequire(import.meta.url).resolve("mermaid/package.json");
const mermaidBundle = path.join(path.dirname(mermaidPackage), "dist", "mermaid.min.js");
// Mermaid's ELK layout, registered as mmdc registers it.
// Its ES module imports its chunks by relative paths, so the page is served from an origin
// of our own that answers with the page and with that folder's files, and nothing else.
const elkPackage = createRequire(import.meta.url).resolve("@mermaid-js/layout-elk/package.json");
const elkFolder = path.join(path.dirname(elkPackage), "dist");
const origin = "http://sclint.invalid/";
const pageHtml = '<!DOCTYPE html><html><body style="margin:0"><div id="container"></div></body></html>';

// What the page may load: the page itself and ELK's files; null for anything else.
function served(address) {
  if (address === origin) return { contentType: "text/html", body: pageHtml };
  if (!address.startsWith(`${origin}elk/`)) return null;
  const file = path.join(elkFolder, new URL(address).pathname.slice("/elk/".length));
  if (!file.startsWith(elkFolder + path.sep) || !fs.existsSync(file)) return null;
  return { contentType: "text/javascript", body: fs.readFileSync(file) };
}

function filesEnding(folder, suffix) {
  return fs
    .readdirSync(folder, { recursive: true })
    .filter((name) => name.endsWith(suffix))
    .sort()
    .map((name) => path.join(folder, name));
}

// In the page: the geometry of the diagram drawn in #container (Graphviz's SVG or
// Mermaid's, told apart by their classes), in page pixels.
function measure() {
  const svg = document.querySelector("#container svg");
  const rect = (element) => {
    const r = element.getBoundingClientRect();
    return [r.left, r.top, r.right, r.bottom];
  };
  const empty = (box) => box[2] - box[0] < 0.5 && box[3] - box[1] < 0.5;
  const union = (boxes) => [
    Math.min(...boxes.map((b) => b[0])),
    Math.min(...boxes.map((b) => b[1])),
    Math.max(...boxes.map((b) => b[2])),
    Math.max(...boxes.map((b) => b[3])),
  ];
  // points every 3 px along a path, and the corners of a polygon, in page pixels
  const linePoints = (shape) => {
    const matrix = shape.getScreenCTM();
    const page = (x, y) => {
      const p = new DOMPoint(x, y).matrixTransform(matrix);
      return [p.x + window.scrollX, p.y + window.scrollY];
    };
    if (shape.tagName === "polygon" || shape.tagName === "polyline") {
      return [...shape.points].map((p) => page(p.x, p.y));
    }
    const length = shape.getTotalLength();
    const step = 3 / Math.max(matrix.a, 1e-6);
    const points = [];
    for (let at = 0; at < length; at += step) {
      const p = shape.getPointAtLength(at);
      points.push(page(p.x, p.y));
    }
    const last = shape.getPointAtLength(length);
    points.push(page(last.x, last.y));
    return points;
  };
  const labels = [];
  const lines = [];
  const nodes = [];
  const frames = [];
  if (svg.querySelector("g.graph")) {
    // Graphviz: g.edge (its path, arrowhead and label text), g.node, g.cluster, each
    // named by its <title> (the report's SVG has no ids): "tail->head" for an edge.  An
    // arrow's label is a node of its own, "ID.label", that its edges run through.
    const title = (element) => element.querySelector("title")?.textContent ?? "";
    for (const edge of svg.querySelectorAll("g.edge")) {
      const points = [...edge.querySelectorAll("path, polygon")].flatMap(linePoints);
      lines.push({ edge: title(edge), points });
      const texts = [...edge.querySelectorAll("text")];
      const boxes = texts.map(rect).filter((b) => !empty(b));
      if (boxes.length) labels.push({ edge: title(edge), text: texts.map((t) => t.textContent).join("\n"), box: union(boxes) });
    }
    for (const node of svg.querySelectorAll("g.node")) {
      const shapes = [...node.querySelectorAll("path, polygon, ellipse, text")].map(rect).filter((b) => !empty(b));
      if (!shapes.length) continue;
      if (title(node).endsWith(".label")) {
        const texts = [...node.querySelectorAll("text")];
        labels.push({ edge: title(node), text: texts.map((t) => t.textContent).join("\n"), box: union(texts.map(rect)) });
      } else nodes.push({ id: title(node), box: union(shapes) });
    }
    for (const cluster of svg.querySelectorAll("g.cluster")) {
      const outline = cluster.querySelector("path, polygon");
      if (outline) frames.push({ id: title(cluster), box: rect(outline) });
    }
  } else {
    // Mermaid: an edge's path[data-edge][data-id] (in g.edgePaths with dagre, elsewhere
    // with ELK), its label g.label[data-id] in g.edgeLabels
    for (const path of svg.querySelectorAll('path[data-edge="true"][data-id]')) {
      lines.push({ edge: path.dataset.id, points: linePoints(path) });
    }
    for (const label of svg.querySelectorAll("g.edgeLabels g.label[data-id]")) {
      const box = rect(label);
      if (!empty(box) && label.textContent.trim()) {
        labels.push({ edge: label.dataset.id, text: label.textContent, box });
      }
    }
    for (const node of svg.querySelectorAll("g.node")) {
      const box = rect(node);
      if (!empty(box)) nodes.push({ id: node.id, box });
    }
    for (const cluster of svg.querySelectorAll("g.statediagram-cluster")) {
      const divider = cluster.querySelector("rect.divider");
      const outline = divider ?? cluster.querySelector("rect.outer");
      if (outline) frames.push({ id: divider ? `region of ${cluster.dataset.id}` : cluster.dataset.id, box: rect(outline) });
    }
  }
  return { labels, lines, nodes, frames };
}

// In the page: draw one diagram into #container and say where each part landed, in page
// pixels: every g.node (a state or a pseudo-state; its id is "<svg id>-state-<Mermaid
// id>-<counter>"), every composite (a cluster with data-id) and every orthogonal region
// (a cluster drawn as a "divider").
async function draw(svgId, definition) {
  const container = document.getElementById("container");
  container.replaceChildren();
  let svg;
  try {
    ({ svg } = await window.mermaid.render(svgId, definition));
  } catch (error) {
    // a failed render leaves its bomb picture behind (d<svgId>): clear it
    document.getElementById(`d${svgId}`)?.remove();
    return { error: String(error.message ?? error) };
  }
  container.innerHTML = svg;
  // at its own size, as mmdc's SVG file shows it (the page would shrink it to its width)
  const drawn = container.querySelector("svg");
  drawn.style.maxWidth = "none";
  drawn.setAttribute("width", drawn.viewBox.baseVal.width);
  drawn.setAttribute("height", drawn.viewBox.baseVal.height);
  const box = (element) => {
    const r = element.getBoundingClientRect();
    return [r.left, r.top, r.right, r.bottom];
  };
  const prefix = `${svgId}-state-`;
  const nodes = [...container.querySelectorAll("g.node")].map((g) => ({
    id: g.id.startsWith(prefix) ? g.id.slice(prefix.length).replace(/-\d+$/, "") : g.id,
    box: box(g),
  }));
  const clusters = [...container.querySelectorAll("g.statediagram-cluster")].map((g) => {
    const divider = g.querySelector("rect.divider");
    return { id: g.dataset.id ?? null, region: divider !== null, box: box(divider ?? g.querySelector("rect.outer") ?? g) };
  });
  return { svg, boxes: { nodes, clusters } };
}

// In the page: show an SVG drawn elsewhere (Graphviz's) at its own size.
function show(svg) {
  const container = document.getElementById("container");
  container.innerHTML = svg.slice(svg.indexOf("<svg"));
}

// A page ready to draw: Mermaid loaded, with ELK, its requests and console errors
// collected in ``problems``.
async function openPage(browser) {
  const problems = [];
  const page = await browser.newPage();
  await page.setViewport({ width: 1600, height: 1200 });
  await page.setRequestInterception(true);
  page.on("request", (request) => {
    if (request.url().startsWith("data:") || request.url() === "about:blank") return request.continue();
    const answer = served(request.url());
    if (answer) return request.respond(answer);
    problems.push(`requested ${request.url()}`);
    return request.abort();
  });
  page.on("console", (message) => {
    if (message.type() === "error") problems.push(`console error: ${message.text()}`);
  });
  page.on("pageerror", (error) => problems.push(`page error: ${error.message}`));
  await page.goto(origin);
  await page.addScriptTag({ path: mermaidBundle });
  await page.evaluate(async (elk) => {
    window.mermaid.registerLayoutLoaders((await import(elk)).default);
    window.mermaid.initialize({ startOnLoad: false });
  }, `${origin}elk/mermaid-layout-elk.esm.mjs`);
  return { page, problems };
}

// One .mmd drawn and measured (or its error written), on a page of openPage.
async function drawFile({ page, problems }, file, svgId) {
  const stem = file.slice(0, -".mmd".length);
  problems.length = 0;
  const drawn = await page.evaluate(draw, svgId, fs.readFileSync(file, "utf-8"));
  if (drawn.error) problems.unshift(drawn.error);
  else {
    fs.writeFileSync(`${stem}.svg`, drawn.svg);
    fs.writeFileSync(`${stem}.boxes.json`, JSON.stringify(drawn.boxes));
    fs.writeFileSync(`${stem}.geometry.json`, JSON.stringify(await page.evaluate(measure)));
  }
  if (problems.length) fs.writeFileSync(`${stem}.error.txt`, problems.join("\n") + "\n");
}

// One SVG drawn elsewhere, measured.
async function measureFile({ page }, file) {
  await page.evaluate(show, fs.readFileSync(file, "utf-8"));
  fs.writeFileSync(`${file.slice(0, -".svg".length)}.geometry.json`, JSON.stringify(await page.evaluate(measure)));
}

async function main() {
  const [folder, ...rest] = process.argv.slice(2);
  if (!folder || rest.length) {
    console.error("usage: node render-diagrams.mjs FOLDER");
    process.exit(2);
  }
  // drawn elsewhere (not Mermaid's of a .mmd beside it): measured only
  const given = filesEnding(folder, ".svg").filter((file) => !fs.existsSync(`${file.slice(0, -".svg".length)}.mmd`));
  const jobs = [
    ...filesEnding(folder, ".mmd").map((file, index) => (page) => drawFile(page, file, `diagram${index}`)),
    ...given.map((file) => (page) => measureFile(page, file)),
  ];
  const browser = await puppeteer.launch(config);
  try {
    // a page per core, each taking the next job when it is done with one: a page is
    // drawn by a renderer process of its own, so the pages draw at the same time
    const pages = Math.max(1, Math.min(os.availableParallelism(), jobs.length));
    let next = 0;
    const work = async (page) => {
      while (next < jobs.length) await jobs[next++](page);
    };
    await Promise.all(Array.from({ length: pages }, async () => work(await openPage(browser))));
  } finally {
    await browser.close();
  }
}

await main();
