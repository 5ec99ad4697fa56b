"""The interactive HTML report (``sclint report``): one self-contained file.

A pure function of (model, findings, the machines' SVGs as dot drew them): a summary,
the findings (filtered in the page by rule and severity, each leading to its state),
and per machine its diagram (pan, zoom, a state's reactions in and out, its findings,
its source, a focus view of it and its neighbours), its transition table and its
statistics.  The diagram is the dot reporter's, the table and the statistics are the
table reporter's: the report only lays them out.

Everything the analysed code names (states, events, messages, paths) is escaped: text
and attributes with ``html.escape``, the SVG re-serialised by ElementTree (which
escapes what it writes), the page's data as JSON with ``<``, ``>`` and ``&`` written
as ``\\u003c`` ..., so no name can close a tag.  The CSS and JavaScript are package
data (``report_assets/``), inlined: the page fetches nothing, and works from file://.
"""

from __future__ import annotations

import html
import json
import urllib.parse
import xml.etree.ElementTree as ET
from importlib import resources
from typing import Any

from sclint import __version__
from sclint.findings import SEVERITIES, Finding
from sclint.model import Location, Model, natural_key
from sclint.replay import Coverage, Replay
from sclint.reporters import table
from sclint.reporters.diagram import MachineDiagram, diagram
from sclint.reporters.dot import MachineDrawing, dot_id, source_href
from sclint.reporters.names import Namer, distinct_ids
from sclint.reporters.path import QUICK_CONFIGURATIONS, ways_to_states
from sclint.reporters.plantuml import plantuml_name, to_plantuml
from sclint.reporters.scxml import to_scxml
from sclint.reporters.text import plural
from sclint.reporters.trace import edge_taken, never_lines
from sclint.reporters.xstate import to_xstate

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"
ASSETS = ("report.css", "report.js")


def asset(name: str) -> str:
    return resources.files("sclint.reporters").joinpath("report_assets").joinpath(name).read_text(encoding="utf-8")


def esc(text: object) -> str:
    return html.escape(str(text), quote=True)


def script_json(data: object) -> str:
    """JSON that is safe inside a <script> element, whatever its strings hold."""
    text = json.dumps(data, ensure_ascii=False, separators=(",", ":"))
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")


def where(location: Location) -> str:
    return f"{location.file}:{location.line}"


class Page:
    """The keys of machines and states in the page, and the data its script reads."""

    def __init__(self, model: Model, findings: list[Finding], link_from: str, replay: Replay | None = None):
        self.model = model
        self.link_from = link_from
        self.replay = replay  # recordings replayed (report --trace): the diagrams show what they took
        #: machines in the table reporter's order, so that statistics columns line up
        self.machines = sorted(model.machines.values(), key=lambda m: natural_key(m.name))
        self.diagrams = {d.usr: d for d in diagram(model, findings)}
        self.machine_key = {m.usr: f"m{i}" for i, m in enumerate(self.machines)}
        self.state_key = {usr: f"m{i}-s{j}" for i, m in enumerate(self.machines) for j, usr in enumerate(m.states)}
        self.findings = findings
        self.rows = {m.usr: table.machine_rows(model, m) for m in self.machines}
        self.data = self.page_data()

    def subject_key(self, finding: Finding) -> tuple[str | None, str | None]:
        """(state key, machine key) a finding leads to."""
        if finding.subject.kind == "state" and finding.subject.usr in self.state_key:
            state = self.state_key[finding.subject.usr]
            return state, state.split("-")[0]
        if finding.subject.kind == "machine":
            return None, self.machine_key.get(finding.subject.usr)
        return None, None

    def page_data(self) -> dict:
        rows: list[dict[str, object]] = []
        states: dict[str, dict[str, Any]] = {}  # by state key: the state's page data
        for machine in self.machines:
            namer = Namer(self.model, machine)
            drawing = self.diagrams[machine.usr]
            ways = ways_to_states(self.model, machine, QUICK_CONFIGURATIONS)
            for usr, state in machine.states.items():
                node = drawing.node(usr)
                states[self.state_key[usr]] = {
                    "name": namer.path(usr),
                    "kind": node.kind,
                    "initial": node.initial,
                    "machine": self.machine_key[machine.usr],
                    "parents": [self.state_key[p] for p in machine.ancestors(usr)],
                    "children": [self.state_key[c.usr] for c in machine.children(usr)],
                    "location": where(state.location),
                    "href": source_href(state.location, self.link_from),
                    "listed": list(node.listed),
                    "way": ways[usr],  # how to get here: the shortest event sequence, as sclint path finds it
                    "out": [],
                    "in": [],
                    "findings": [],
                }
                if self.replay is not None:
                    coverage = self.replay.coverage.get(machine.usr)
                    states[self.state_key[usr]]["entered"] = coverage.entered[usr] if coverage else 0
            for row in self.rows[machine.usr]:
                source = self.state_key[row.reaction.state]
                targets = [self.state_key[t] for t in row.reaction.targets if t in machine.states]
                states[source]["out"].append(len(rows))
                for target in dict.fromkeys(targets):
                    states[target]["in"].append(len(rows))
                rows.append({"state": source, "targets": targets, "cells": row.cells()[1:]})
        for index, finding in enumerate(self.findings):
            key, _ = self.subject_key(finding)
            if key:
                states[key]["findings"].append(index)
        return {
            "states": states,
            "rows": rows,
            "findings": [
                {"severity": f.severity, "label": f.label, "message": f.message, "location": where(f.location)}
                for f in self.findings
            ],
        }


def interactive_svg(svg: str, page: Page, drawing: MachineDiagram) -> str:
    """dot's SVG of one machine, ready for the page: each state's node or cluster
    (found by its <title>) says which state it is and takes the keyboard focus; each
    reaction's edge says which states it joins; links and ids are dropped (a click
    selects, the details give the source link)."""
    root = parse_svg(svg)
    titles = {}
    for usr, node in drawing.states.items():
        titles[f"cluster.{dot_id(usr)}" if node.kind == "composite" else dot_id(usr)] = usr
    edges = edge_ends(drawing)
    coverage = None
    if page.replay is not None:
        coverage = page.replay.coverage.get(drawing.usr) or Coverage(page.model.machines[drawing.usr])
        covered = coverage.states_covered()
        taken = arrows_taken(drawing, coverage)
    for group in root.iter(f"{{{SVG_NS}}}g"):
        kind = group.get("class")
        title = group.find(f"{{{SVG_NS}}}title")
        name = title.text if title is not None else None
        if kind in ("node", "cluster") and name in titles:
            key = page.state_key[titles[name]]
            run = "" if coverage is None else " entered" if titles[name] in covered else " never-entered"
            group.set("class", f"{kind} state{run}")
            group.set("data-state", key)
            group.set("tabindex", "0")
            group.set("role", "button")
            group.set("aria-label", f"state {page.data['states'][key]['name']}")
        elif kind in ("edge", "node") and group.get("id", "") in edges:  # an arrow's edges and label
            source, targets = edges[group.get("id", "")]
            group.set("data-from", page.state_key[source])
            group.set("data-to", " ".join(page.state_key[t] for t in targets))
            if coverage is not None:
                group.set("class", f"{kind} {'taken' if taken[group.get('id', '')] else 'never-taken'}")
    root.set("class", "diagram" if coverage is None else "diagram traced")
    return without_links(root)


def edge_ends(drawing: MachineDiagram) -> dict[str, tuple[str, list[str]]]:
    """The dot ids of the parts of each arrow (its two edges and its label): (source
    state, target states)."""
    dot = MachineDrawing(drawing, ".")
    found = {}
    for arrow in dot.arrows:
        ident = dot.arrow_id(arrow)
        ends = (arrow.first.source, sorted({e.target for e in arrow.edges if e.target_kind == "state"}))
        found[ident] = found[f"{ident}.out"] = found[f"{ident}.label"] = ends
    return found


def arrows_taken(drawing: MachineDiagram, coverage: Coverage) -> dict[str, int]:
    """How often the run took each arrow's reactions, by the dot ids of its parts."""
    dot = MachineDrawing(drawing, ".")
    found = {}
    for arrow in dot.arrows:
        ident = dot.arrow_id(arrow)
        count = sum(edge_taken(coverage, edge) for edge in arrow.edges)
        found[ident] = found[f"{ident}.out"] = found[f"{ident}.label"] = count
    return found


def render(
    model: Model,
    findings: list[Finding],
    svgs: dict[str, str],
    *,
    legend: str | None = None,
    link_from: str = ".",
    replay: Replay | None = None,
) -> str:
    """The page: ``svgs`` holds each machine's SVG (by USR), ``legend`` dot's legend,
    ``link_from`` the folder the page is written to (source links are relative to it);
    ``replay``: recordings replayed, whose runs the diagrams and each machine's section
    show (the SVGs drawn ``with_counts``)."""
    page = Page(model, findings, link_from, replay)
    stats_heading, stats_lines = table.statistic_rows(table.statistics(model, findings))
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>sclint report: {esc(summary_line(page))}</title>",
        f"<style>{asset('report.css')}</style>",
        "</head><body>",
        f'<header><h1>sclint report</h1><p class="generator">sclint {esc(__version__)}</p></header>',
        summary_section(page, stats_heading, stats_lines),
        findings_section(page),
    ]
    for index, machine in enumerate(page.machines):
        drawing = page.diagrams[machine.usr]
        svg = interactive_svg(svgs[machine.usr], page, drawing) if machine.usr in svgs else ""
        column = [(line[0], line[index + 1]) for line in stats_lines]
        parts.append(machine_section(page, machine, svg, column))
    if legend:
        legend_svg = without_links(parse_svg(legend))
        parts.append(f'<section class="legend"><details><summary>Legend</summary>{legend_svg}</details></section>')
    parts += [
        f'<script type="application/json" id="sclint-data">{script_json(page.data)}</script>',
        f"<script>{asset('report.js')}</script>",
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def parse_svg(svg: str) -> ET.Element:
    ET.register_namespace("", SVG_NS)
    ET.register_namespace("xlink", XLINK_NS)
    return ET.fromstring(svg)


def without_links(root: ET.Element) -> str:
    """The SVG as text, without dot's ids (the page's own ids must stay unique) and
    links (the page selects on a click instead)."""
    for element in root.iter():
        element.attrib.pop("id", None)
        element.attrib.pop(f"{{{XLINK_NS}}}href", None)
    return ET.tostring(root, encoding="unicode")


def summary_line(page: Page) -> str:
    counts = table.severity_counts(page.findings)
    found = ", ".join(plural(counts[s], s) for s in reversed(SEVERITIES) if counts[s]) or "no findings"
    return f"{plural(len(page.machines), 'machine')}, {found}"


def summary_section(page: Page, heading: tuple[str, ...], lines: list[tuple[str, ...]]) -> str:
    model = page.model
    states = sum(len(m.states) for m in page.machines)
    reactions = sum(len(rows) for rows in page.rows.values())
    counts = table.severity_counts(page.findings)
    figures = [
        ("machines", len(page.machines)),
        ("states", states),
        ("reactions", reactions),
        *((f"{severity}s", counts[severity]) for severity in reversed(SEVERITIES)),
        ("translation units analysed", len(model.files)),
        ("failed", len(model.failures)),
    ]
    cells = "".join(
        f'<div class="figure" data-figure="{esc(label)}"><span class="value">{value}</span>'
        f'<span class="label">{esc(label)}</span></div>'
        for label, value in figures
    )
    out = [f'<section id="summary"><h2>Summary</h2><div class="figures">{cells}</div>']
    if not page.machines:
        out.append('<p class="none">No state machine found in the input.</p>')
    lost = [
        f"{failure.file}: {failure.message} (no facts: its machines are missing from this report)"
        for failure in model.failures
    ]
    lost += [f"{where(u.location)}: state {u.name} is in no machine: {u.reason}" for u in model.unplaced]
    lost += [
        f"{where(s.location)}: state {s.name}: {reason}"
        for m in page.machines
        for s in m.states.values()
        for reason in s.unresolved
    ]
    if lost:
        items = "".join(f"<li>{esc(line)}</li>" for line in lost)
        out.append(f'<div class="unseen"><h3>What sclint could not see</h3><ul>{items}</ul></div>')
    if page.machines:
        head = "".join(f"<th>{esc(cell)}</th>" for cell in heading)
        body = "".join(
            f"<tr><th>{esc(line[0])}</th>" + "".join(f"<td>{esc(cell)}</td>" for cell in line[1:]) + "</tr>"
            for line in lines
        )
        out.append(
            f'<details class="all-statistics"><summary>Statistics of every machine</summary>'
            f'<table class="statistics"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></details>'
        )
    out.append("</section>")
    return "".join(out)


def findings_section(page: Page) -> str:
    rules = sorted({(f.rule, f.label) for f in page.findings})
    rule_options = "".join(f'<option value="{esc(rule)}">{esc(label)}</option>' for rule, label in rules)
    severity_options = "".join(f'<option value="{s}">{s}</option>' for s in reversed(SEVERITIES))
    rows = []
    for finding in page.findings:
        state, machine = page.subject_key(finding)
        notes = "".join(
            f'<div class="related">{esc(where(r.location))}: note: {esc(r.message)}</div>' for r in finding.related
        )
        if state:
            lead = f'<button class="goto" data-state="{state}">{esc(page.data["states"][state]["name"])}</button>'
        elif machine:
            lead = f'<button class="goto" data-machine="{machine}">{esc(finding.subject.name)}</button>'
        else:
            lead = esc(finding.subject.name)
        location = finding.location
        rows.append(
            f'<tr data-rule="{esc(finding.rule)}" data-severity="{esc(finding.severity)}"'
            + (f' data-state="{state}"' if state else "")
            + f'><td class="severity {esc(finding.severity)}">{esc(finding.severity)}</td>'
            f"<td>{esc(finding.label)}</td><td>{esc(finding.message)}{notes}</td>"
            f'<td><a href="{esc(source_href(location, page.link_from))}">'
            f"{esc(where(location))}:{location.column}</a></td><td>{lead}</td></tr>"
        )
    total = len(page.findings)
    return (
        '<section id="findings"><h2>Findings</h2><div class="filters">'
        f'<label>Rule <select id="rule-filter"><option value="">all rules</option>{rule_options}</select></label>'
        f'<label>Severity <select id="severity-filter"><option value="">all severities</option>{severity_options}'
        f'</select></label><span id="findings-shown">{total} of {total} shown</span></div>'
        '<table class="findings"><thead><tr><th>Severity</th><th>Rule</th><th>Message</th><th>Location</th>'
        f"<th>About</th></tr></thead><tbody>{''.join(rows)}</tbody></table>"
        + ("" if rows else '<p class="none">No findings.</p>')
        + "</section>"
    )


TOOLBAR = (
    ("zoom-in", "+", "Zoom in (+)"),
    ("zoom-out", "\u2212", "Zoom out (\u2212)"),
    ("fit", "Fit", "Fit the diagram to the view (0)"),
    ("actual", "1:1", "Actual size (1)"),
    ("focus", "Focus", "Show only the selected state, its parents and its neighbours (F)"),
)


#: The exports a machine's section offers as downloads: (label, extension, media type).
EXPORTS = (
    ("PlantUML", ".puml", "text/plain"),
    ("SCXML", ".scxml", "application/scxml+xml"),
    ("XState", ".json", "application/json"),
)


def downloads(page: Page, machine) -> str:
    """Links that save the machine as ``sclint export`` writes it (with the findings the
    report shows), held in the page as data: URLs, so that they work offline too."""
    name = distinct_ids([(m.usr, m.name) for m in page.machines], plantuml_name)[machine.usr]
    texts = (
        to_plantuml(page.model, machine.usr, page.findings, link_from=page.link_from),
        to_scxml(page.model, machine.usr, page.findings),
        to_xstate(page.model, machine.usr, page.findings),
    )
    links = [
        f'<a download="{esc(name + extension)}" href="data:{kind};charset=utf-8,{urllib.parse.quote(text)}">'
        f"{esc(label)}</a>"
        for (label, extension, kind), text in zip(EXPORTS, texts, strict=True)
    ]
    return f'<p class="downloads">Download as {", ".join(links)} (sclint export)</p>'


def machine_section(page: Page, machine, svg: str, statistics: list[tuple[str, str]]) -> str:
    key = page.machine_key[machine.usr]
    drawing = page.diagrams[machine.usr]
    buttons = "".join(
        f'<button type="button" data-action="{action}" title="{esc(tip)}"'
        + (' aria-pressed="false" disabled' if action == "focus" else "")
        + f">{esc(text)}</button>"
        for action, text, tip in TOOLBAR
    )
    row_html = []
    first = sum(len(page.rows[m.usr]) for m in page.machines[: page.machines.index(machine)])
    for offset, row in enumerate(page.rows[machine.usr]):
        cells = "".join(f"<td>{esc(cell)}</td>" for cell in row.cells()[1:])
        state = page.state_key[row.reaction.state]
        shadowed = ' class="shadowed"' if row.shadowed else ""
        row_html.append(f'<tr data-row="{first + offset}" data-state="{state}"{shadowed}>{cells}</tr>')
    head = "".join(f"<th>{esc(h)}</th>" for h in table.HEADINGS[1:])
    stats = "".join(f"<tr><th>{esc(label)}</th><td>{esc(value)}</td></tr>" for label, value in statistics)
    title = f"{machine.kind} machine, {where(machine.location)}"
    if drawing.mark.messages:
        title += "; " + "; ".join(drawing.mark.messages)
    viewer = (
        f'<div class="viewer"><div class="toolbar" role="toolbar" aria-label="diagram of {esc(machine.name)}">'
        f'{buttons}<span class="zoom-level"></span><span class="hint">wheel: zoom, drag: pan, '
        "Tab or arrows: states, Enter: select, F: focus</span></div>"
        '<div class="focus-card" hidden></div>'
        f'<div class="viewport"><div class="canvas">{svg}</div></div></div>'
    )
    details = (
        '<aside class="details" aria-live="polite"><p class="placeholder">'
        "Click a state (or Tab to it and press Enter) to see its reactions, findings and source.</p></aside>"
    )
    return (
        f'<section class="machine" id="{key}" data-machine="{key}">'
        f"<h2>{esc(machine.name)} <small>{esc(title)}</small></h2>"
        f"{downloads(page, machine)}"
        f'<div class="explorer">{viewer}{details}</div>'
        f"{run_section(page, machine)}"
        f"<details open><summary>Transition table ({plural(len(row_html), 'reaction')})</summary>"
        f'<div class="table-scroll"><table class="transitions"><thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(row_html)}</tbody></table></div></details>"
        f'<details><summary>Statistics</summary><table class="statistics">{stats}</table></details>'
        "</section>"
    )


def run_section(page: Page, machine) -> str:
    """What the recorded runs did of the machine (report --trace): its figures, and what
    they never entered or took."""
    if page.replay is None:
        return ""
    said, never_entered, never_taken = never_lines(page.model, machine, page.replay.coverage.get(machine.usr))
    lists = [
        f'<h3>{esc(heading)} ({len(lines)})</h3><ul class="{kind}">'
        + "".join(f"<li>{esc(line)}</li>" for line in lines)
        + "</ul>"
        for heading, kind, lines in (
            ("Never entered", "never-entered", never_entered),
            ("Never taken", "never-taken", never_taken),
        )
        if lines
    ]
    return f'<div class="run"><h3>Recorded runs</h3><p class="figures">{esc(said)}</p>{"".join(lists)}</div>'
