// Runs exported machines in the real SCXML and XState interpreters, many in one process:
//
//   node tools/run-statecharts.mjs < jobs.json > results.json
//
// jobs.json: {"scxml": [JOB], "xstate": [JOB]}, each JOB {"name", "document" (the SCXML
// text, or the XState config), "runs": [[{"event", "data"}...]...], "paths" (XState only,
// or null)}.  results.json: {"scxml": [RESULT], "xstate": [RESULT]} in the same order,
// each RESULT {"name", "error" (null, or why the interpreter refused the machine), "runs":
// [[leaves after start, after each event...]...], "paths"}.  Leaves are the ids of the
// active atomic and final states, sorted.
//
// "paths": {"events": {leaves (JSON): [{"type", "result"}...]}, "otherwise": [...]}: the
// events @xstate/graph may send in a snapshot with those leaves (else "otherwise"); the
// RESULT's "paths" gives, for the leaves of each snapshot it reaches, the shortest path
// there: {leaves (JSON): [{"type", "result"}...]}.
//
// SCION (@scion-scxml/scxml) interprets SCXML as the W3C recommendation says, XState as
// XState v5 does; a custom reaction's guard (reactReturns) compares the event's result.
import fs from "node:fs";
import { createRequire } from "node:module";
import { createActor, createMachine } from "xstate";
import { getShortestPaths } from "@xstate/graph";

const require = createRequire(import.meta.url);
const scion = require("@scion-scxml/scxml");

function scxmlModel(name, text) {
  return new Promise((resolve, reject) => {
    scion.documentStringToModel(`${name}.scxml`, text, (err, model) => {
      if (err) return reject(err);
      model.prepare((err, fnModel) => (err ? reject(err) : resolve(fnModel)));
    });
  });
}

async function runScxml(job) {
  const result = { name: job.name, error: null, runs: [] };
  let fnModel;
  try {
    fnModel = await scxmlModel(job.name, job.document);
  } catch (err) {
    result.error = String(err && err.stack ? err.stack : err);
    return result;
  }
  for (const run of job.runs) {
    const errors = [];
    const chart = new scion.core.Statechart(fnModel);
    chart.on("onError", (err) => errors.push(String(err.message || err)));
    const seen = [[...chart.start()].sort()];
    for (const { event, data } of run) seen.push([...chart.gen({ name: event, data })].sort());
    if (errors.length) result.error = errors.join("\n");
    result.runs.push(seen);
  }
  return result;
}

const reactReturns = ({ event }, params) => event.result === params.result;

function leaves(snapshot) {
  return snapshot._nodes
    .filter((node) => node.type === "atomic" || node.type === "final")
    .map((node) => node.id)
    .sort();
}

// A snapshot as @xstate/graph tells them apart: by its value, as by default, and by what
// its history nodes hold, which decides where they lead (the default leaves it out and so
// would take two snapshots that differ only in their history for one).
function serializeState(snapshot) {
  const history = Object.entries(snapshot.historyValue || {})
    .map(([node, states]) => [node, states.map((state) => state.id).sort()])
    .sort();
  return JSON.stringify({ value: snapshot.value, history });
}

function shortestPaths(machine, { events, otherwise }) {
  const found = {};
  const offered = (snapshot) => events[JSON.stringify(leaves(snapshot))] || otherwise;
  for (const path of getShortestPaths(machine, { events: offered, serializeState })) {
    const key = JSON.stringify(leaves(path.state));
    const steps = path.steps.slice(1).map(({ event }) => ({ type: event.type, result: event.result ?? null }));
    if (!(key in found) || steps.length < found[key].length) found[key] = steps;
  }
  return found;
}

function runXstate(job) {
  const result = { name: job.name, error: null, runs: [], paths: null };
  let machine;
  try {
    machine = createMachine(job.document).provide({ guards: { reactReturns } });
    for (const run of job.runs) {
      const actor = createActor(machine);
      actor.start();
      const seen = [leaves(actor.getSnapshot())];
      for (const { event, data } of run) {
        actor.send({ type: event, result: data });
        seen.push(leaves(actor.getSnapshot()));
      }
      actor.stop();
      result.runs.push(seen);
    }
    if (job.paths) result.paths = shortestPaths(machine, job.paths);
  } catch (err) {
    result.error = String(err && err.stack ? err.stack : err);
  }
  return result;
}

const jobs = JSON.parse(fs.readFileSync(0, "utf-8"));
const results = { scxml: [], xstate: [] };
for (const job of jobs.scxml || []) results.scxml.push(await runScxml(job));
for (const job of jobs.xstate || []) results.xstate.push(runXstate(job));
process.stdout.write(JSON.stringify(results));
