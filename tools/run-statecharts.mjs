// Runs exported machines in the real SCXML and XState interpreters, many in one process:
//
//   node tools/run-statecharts.mjs < jobs.json > results.json
//
// jobs.json: {"scxml": [JOB], "xstate": [JOB]}, each JOB {"name", "document" (the SCXML
// text, or the XState config), "runs": [[{"event", "data"}...]...], "paths": [event...]}.
// results.json: {"scxml": [RESULT], "xstate": [RESULT]} in the same order, each RESULT
// {"name", "error" (null, or why the interpreter refused the machine), "runs": [[leaves
// after start, after each event...]...], "paths": {leaves: length of the shortest event
// sequence reaching them}} (paths: XState only, by @xstate/graph; "paths" lists the
// events it may send).  Leaves are the ids of the active atomic and final states, sorted.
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

function runXstate(job) {
  const result = { name: job.name, error: null, runs: [], paths: {} };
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
    if (job.paths) {
      const events = job.paths.map((type) => ({ type }));
      for (const path of getShortestPaths(machine, { events })) {
        const key = JSON.stringify(leaves(path.state));
        const length = path.steps.length - 1; // the first step is the initial state
        if (!(key in result.paths) || length < result.paths[key]) result.paths[key] = length;
      }
    }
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
