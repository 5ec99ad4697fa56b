// sclint report: the page's behaviour. Inlined by sclint/reporters/report.py; nothing is fetched.
// The data (states, reactions, findings) is the JSON of #sclint-data; every text from the
// analysed code is put in the page with textContent, never as HTML.
(function () {
  "use strict";

  const data = JSON.parse(document.getElementById("sclint-data").textContent);
  const MIN_SCALE = 0.02;
  const MAX_SCALE = 8;
  const ZOOM_STEP = 1.25;
  const DRAG_THRESHOLD = 4; // pixels a press moves before it pans rather than clicks

  function element(tag, attributes, ...children) {
    const made = document.createElement(tag);
    for (const [name, value] of Object.entries(attributes || {})) {
      made.setAttribute(name, value);
    }
    for (const child of children) {
      made.append(child instanceof Node ? child : document.createTextNode(String(child)));
    }
    return made;
  }

  /** One machine's diagram: pan, zoom, selection and focus. */
  class Viewer {
    constructor(section) {
      this.section = section;
      this.viewport = section.querySelector(".viewport");
      this.canvas = section.querySelector(".canvas");
      this.svg = this.canvas.querySelector("svg");
      this.details = section.querySelector(".details");
      this.level = section.querySelector(".zoom-level");
      this.focusButton = section.querySelector('[data-action="focus"]');
      this.card = section.querySelector(".focus-card");
      this.states = new Map();
      this.scale = 1;
      this.x = 0;
      this.y = 0;
      this.selected = null;
      this.focusing = false;
      if (!this.svg) {
        return;
      }
      for (const node of this.svg.querySelectorAll("g.state[data-state]")) {
        this.states.set(node.dataset.state, node);
      }
      this.width = this.svg.width.baseVal.value;
      this.height = this.svg.height.baseVal.value;
      this.listen();
      this.fit();
    }

    apply() {
      this.canvas.style.transform = `translate(${this.x}px, ${this.y}px) scale(${this.scale})`;
      this.level.textContent = `${Math.round(this.scale * 100)}%`;
    }

    /** Show the box (in diagram pixels; default: all of it) as large as the view allows. */
    fit(box, largest) {
      const area = box || { left: 0, top: 0, width: this.width, height: this.height };
      const margin = 24;
      const width = Math.max(this.viewport.clientWidth - 2 * margin, 1);
      const height = Math.max(this.viewport.clientHeight - 2 * margin, 1);
      const scale = Math.min(width / Math.max(area.width, 1), height / Math.max(area.height, 1), largest || 1);
      this.scale = Math.min(Math.max(scale, MIN_SCALE), MAX_SCALE);
      this.x = this.viewport.clientWidth / 2 - (area.left + area.width / 2) * this.scale;
      this.y = this.viewport.clientHeight / 2 - (area.top + area.height / 2) * this.scale;
      this.apply();
    }

    /** Zoom by a factor around a point of the view (default: its centre). */
    zoom(factor, atX, atY) {
      const x = atX === undefined ? this.viewport.clientWidth / 2 : atX;
      const y = atY === undefined ? this.viewport.clientHeight / 2 : atY;
      const scale = Math.min(Math.max(this.scale * factor, MIN_SCALE), MAX_SCALE);
      this.x = x - ((x - this.x) * scale) / this.scale;
      this.y = y - ((y - this.y) * scale) / this.scale;
      this.scale = scale;
      this.apply();
    }

    /** A drawn part's box in diagram pixels (unscaled), whatever the view. */
    boxOf(parts) {
      const origin = this.canvas.getBoundingClientRect();
      let left = Infinity;
      let top = Infinity;
      let right = -Infinity;
      let bottom = -Infinity;
      for (const part of parts) {
        const rect = part.getBoundingClientRect();
        left = Math.min(left, rect.left);
        top = Math.min(top, rect.top);
        right = Math.max(right, rect.right);
        bottom = Math.max(bottom, rect.bottom);
      }
      return {
        left: (left - origin.left) / this.scale,
        top: (top - origin.top) / this.scale,
        width: (right - left) / this.scale,
        height: (bottom - top) / this.scale,
      };
    }

    /** Bring a state into the middle of the view when it is not wholly in it. */
    reveal(key) {
      const node = this.states.get(key);
      if (!node) {
        return;
      }
      const rect = node.getBoundingClientRect();
      const view = this.viewport.getBoundingClientRect();
      if (rect.left >= view.left && rect.right <= view.right && rect.top >= view.top && rect.bottom <= view.bottom) {
        return;
      }
      const box = this.boxOf([node]);
      this.x = this.viewport.clientWidth / 2 - (box.left + box.width / 2) * this.scale;
      this.y = this.viewport.clientHeight / 2 - (box.top + box.height / 2) * this.scale;
      this.apply();
    }

    listen() {
      this.viewport.addEventListener(
        "wheel",
        (event) => {
          event.preventDefault();
          const view = this.viewport.getBoundingClientRect();
          this.zoom(Math.exp(-event.deltaY * 0.0015), event.clientX - view.left, event.clientY - view.top);
        },
        { passive: false },
      );
      let press = null;
      this.viewport.addEventListener("pointerdown", (event) => {
        if (event.button === 0) {
          press = { x: event.clientX, y: event.clientY, fromX: this.x, fromY: this.y, dragging: false };
          press.id = event.pointerId;
        }
      });
      this.viewport.addEventListener("pointermove", (event) => {
        if (!press) {
          return;
        }
        const dx = event.clientX - press.x;
        const dy = event.clientY - press.y;
        if (!press.dragging && Math.hypot(dx, dy) >= DRAG_THRESHOLD) {
          press.dragging = true;
          this.viewport.setPointerCapture(press.id); // only now: a plain click still reaches its state
          this.viewport.classList.add("dragging");
        }
        if (press.dragging) {
          this.x = press.fromX + dx;
          this.y = press.fromY + dy;
          this.apply();
        }
      });
      const release = () => {
        if (press && press.dragging) {
          this.viewport.classList.remove("dragging");
          this.dragged = true; // the click that ends a drag selects nothing
        }
        press = null;
      };
      this.viewport.addEventListener("pointerup", release);
      this.viewport.addEventListener("pointercancel", release);
      this.viewport.addEventListener("click", (event) => {
        if (this.dragged) {
          this.dragged = false;
          return;
        }
        const node = event.target.closest("g.state");
        if (node) {
          this.select(node.dataset.state);
        }
      });
      // focus moves the (hidden) scroll of the view to show a state; the transform does that
      this.viewport.addEventListener("scroll", () => {
        this.viewport.scrollLeft = 0;
        this.viewport.scrollTop = 0;
      });
      this.svg.addEventListener("focusin", (event) => {
        const node = event.target.closest("g.state");
        if (node) {
          this.reveal(node.dataset.state);
        }
      });
      this.svg.addEventListener("keydown", (event) => {
        const node = event.target.closest("g.state");
        if (!node) {
          return;
        }
        const directions = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
        if (event.key === "Enter" || event.key === " ") {
          event.preventDefault();
          this.select(node.dataset.state);
        } else if (event.key in directions) {
          event.preventDefault();
          const next = this.neighbourTowards(node, ...directions[event.key]);
          if (next) {
            next.focus();
            this.select(next.dataset.state);
          }
        }
      });
      this.section.addEventListener("keydown", (event) => {
        if (event.target.closest("select, input, textarea") || event.ctrlKey || event.metaKey || event.altKey) {
          return;
        }
        const actions = { "+": "zoom-in", "=": "zoom-in", "-": "zoom-out", 0: "fit", 1: "actual", f: "focus" };
        actions.F = "focus";
        if (event.key in actions) {
          event.preventDefault();
          this.act(actions[event.key]);
        } else if (event.key === "Escape" && this.focusing) {
          this.setFocus(false);
        }
      });
      for (const button of this.section.querySelectorAll(".toolbar button")) {
        button.addEventListener("click", () => this.act(button.dataset.action));
      }
    }

    act(action) {
      if (action === "zoom-in") {
        this.zoom(ZOOM_STEP);
      } else if (action === "zoom-out") {
        this.zoom(1 / ZOOM_STEP);
      } else if (action === "fit") {
        this.fit();
      } else if (action === "actual") {
        this.zoom(1 / this.scale);
      } else if (action === "focus" && this.selected) {
        this.setFocus(!this.focusing);
      }
    }

    /** The state nearest to ``node`` in a direction (dx, dy), by the centres of their boxes;
     * never one whose box holds node's (an outer state's centre may lie below its inner
     * states: ↓ went out to it instead of to the next state).  From an outer state, the
     * arrows go into it. */
    neighbourTowards(node, dx, dy) {
      const holds = (outer, inner) =>
        outer.left <= inner.left && outer.top <= inner.top && outer.right >= inner.right && outer.bottom >= inner.bottom;
      const box = node.getBoundingClientRect();
      const centre = (part) => {
        const rect = part.getBoundingClientRect();
        return { x: (rect.left + rect.right) / 2, y: (rect.top + rect.bottom) / 2 };
      };
      const from = centre(node);
      let best = null;
      let bestScore = Infinity;
      for (const other of this.states.values()) {
        const otherBox = other.getBoundingClientRect();
        if (other === node || holds(otherBox, box)) {
          continue;
        }
        const to = centre(other);
        const along = (to.x - from.x) * dx + (to.y - from.y) * dy;
        if (along <= 0) {
          continue;
        }
        const across = Math.abs((to.x - from.x) * dy) + Math.abs((to.y - from.y) * dx);
        const score = along + 2 * across;
        if (score < bestScore) {
          bestScore = score;
          best = other;
        }
      }
      return best;
    }

    select(key) {
      if (this.selected) {
        this.states.get(this.selected)?.classList.remove("selected");
      }
      this.selected = key;
      this.states.get(key)?.classList.add("selected");
      for (const row of document.querySelectorAll("tr.current")) {
        row.classList.remove("current");
      }
      for (const row of document.querySelectorAll(`tr[data-state="${key}"]`)) {
        row.classList.add("current");
      }
      this.focusButton.disabled = false;
      this.showDetails(key);
      if (this.focusing) {
        this.setFocus(true);
      } else {
        this.reveal(key);
      }
    }

    /** The focus set of a state: itself, its parents and inner states (unless ``withContainers`` is false),
     * and the states its reactions join it with. */
    neighbourhood(key, withContainers = true) {
      const state = data.states[key];
      const around = new Set(withContainers ? [key, ...state.parents, ...state.children] : [key]);
      for (const index of state.out) {
        data.rows[index].targets.forEach((target) => around.add(target));
      }
      for (const index of state.in) {
        around.add(data.rows[index].state);
      }
      return around;
    }

    setFocus(on) {
      this.focusing = on;
      this.focusButton.setAttribute("aria-pressed", String(on));
      this.svg.classList.toggle("focusing", on);
      for (const part of this.svg.querySelectorAll(".in-focus")) {
        part.classList.remove("in-focus");
      }
      this.card.hidden = !on;
      if (!on) {
        this.fit();
        return;
      }
      this.showCard(this.selected);
      const around = this.neighbourhood(this.selected);
      for (const key of around) {
        this.states.get(key)?.classList.add("in-focus");
      }
      for (const edge of this.svg.querySelectorAll("g.edge[data-from], g.node[data-from]")) {
        const targets = edge.dataset.to.split(" ");
        const touches = edge.dataset.from === this.selected || targets.includes(this.selected);
        if (touches && around.has(edge.dataset.from)) {
          edge.classList.add("in-focus");
        }
      }
      // the view fits the state and the states its reactions join it with; a composite
      // counts by its name (its frame may be most of the drawing), parents are not fitted
      const fitted = [...this.neighbourhood(this.selected, false)].map((key) => this.states.get(key)).filter(Boolean);
      const named = (node) => (node.classList.contains("cluster") ? node.querySelector("text") || node : node);
      this.fit(this.boxOf(fitted.map(named)), 2);
    }

    /** The focus view's card: the state with its parents, what enters it and where it goes. */
    showCard(key) {
      const state = data.states[key];
      const arrow = (index) => element("span", { class: "arrow" }, ` \u2014${data.rows[index].cells[1]}\u2192 `);
      const into = state.in.map((index) => element("li", {}, this.stateButton(data.rows[index].state), arrow(index)));
      const out = state.out.map((index) => {
        const row = data.rows[index];
        const [, , , kind, written] = row.cells; // state, event, timer, kind, targets, ...
        const targets = row.targets.length ? this.stateButtons(row.targets, ", ") : [written || kind];
        return element("li", {}, arrow(index), ...targets);
      });
      const parents = [...state.parents].reverse();
      this.card.replaceChildren(
        element("div", { class: "column in" }, element("h4", {}, `In (${into.length})`), element("ul", {}, ...into)),
        element(
          "div",
          { class: "column self" },
          element("h4", {}, "Focus"),
          element("p", { class: "parents" }, ...(parents.length ? this.stateButtons(parents, " / ") : ["the machine"])),
          element("p", { class: "name" }, data.states[key].name),
        ),
        element("div", { class: "column out" }, element("h4", {}, `Out (${out.length})`), element("ul", {}, ...out)),
      );
    }

    stateButton(key) {
      const button = element("button", { type: "button", class: "link", "data-goto": key }, data.states[key].name);
      button.addEventListener("click", () => {
        this.select(key);
        this.states.get(key)?.focus({ preventScroll: true });
      });
      return button;
    }

    /** Reactions as the transition table has them, one a line: out of the state, its event
     * and targets; into it, the source and event; then kind, timer, action and location. */
    reactionList(indexes, direction) {
      if (!indexes.length) {
        return element("p", { class: "empty" }, `no reactions ${direction}`);
      }
      const items = indexes.map((index) => {
        const [, event, timer, kind, targets, action, location] = data.rows[index].cells;
        const row = data.rows[index];
        const ends =
          direction === "in"
            ? [this.stateButton(row.state), ` \u2014${event}\u2192`]
            : [`${event} \u2192 `, ...(row.targets.length ? this.stateButtons(row.targets, ", ") : [targets])];
        const meta = [kind, timer, action, location].filter(Boolean).join(" \u00b7 ");
        return element("li", { "data-row": index }, ...ends, element("span", { class: "meta" }, meta));
      });
      return element("ul", { class: `reactions-${direction}` }, ...items);
    }

    stateButtons(keys, separator) {
      return keys.flatMap((key, i) => (i ? [separator, this.stateButton(key)] : [this.stateButton(key)]));
    }

    showDetails(key) {
      const state = data.states[key];
      const initial = state.initial ? ", initial in its region" : "";
      const parts = [
        element("h3", { class: "state-name" }, state.name),
        element("p", { class: "kind" }, (state.kind === "composite" ? "composite state" : "state") + initial),
        element("p", { class: "source" }, "Source: ", element("a", { href: state.href }, state.location)),
      ];
      parts.push(element("h3", {}, "How to get here"), element("p", { class: "way" }, state.way));
      if (state.entered !== undefined) {
        const times = state.entered === 1 ? "once" : `${state.entered} times`;
        parts.push(element("h3", {}, "In the recorded runs"), element("p", { class: "entered" }, `entered ${times}`));
      }
      const parents = [...state.parents].reverse();
      parts.push(element("h3", {}, "Inside"));
      parts.push(
        parents.length
          ? element("p", { class: "parents" }, ...this.stateButtons(parents, " / "))
          : element("p", { class: "parents empty" }, "the machine"),
      );
      if (state.children.length) {
        const children = element("p", { class: "children" }, ...this.stateButtons(state.children, ", "));
        parts.push(element("h3", {}, "Inner states"), children);
      }
      parts.push(element("h3", {}, `Reactions out (${state.out.length})`), this.reactionList(state.out, "out"));
      parts.push(element("h3", {}, `Reactions in (${state.in.length})`), this.reactionList(state.in, "in"));
      if (state.listed.length) {
        const listed = element("ul", {}, ...state.listed.map((line) => element("li", {}, line)));
        parts.push(element("h3", {}, "Listed in the state"), listed);
      }
      parts.push(element("h3", {}, `Findings (${state.findings.length})`));
      parts.push(
        state.findings.length
          ? element("ul", { class: "state-findings" }, ...state.findings.map((index) => {
            const finding = data.findings[index];
            const line = `${finding.severity}: ${finding.message} [${finding.label}] (${finding.location})`;
            return element("li", { class: finding.severity }, line);
          }))
          : element("p", { class: "empty" }, "no findings"),
      );
      this.details.replaceChildren(...parts);
    }
  }

  const viewers = new Map();
  for (const section of document.querySelectorAll("section.machine")) {
    viewers.set(section.dataset.machine, new Viewer(section));
  }

  /** Show a state of some machine: its section in view, the state selected and centred. */
  function goTo(key) {
    const viewer = viewers.get(data.states[key].machine);
    viewer.section.scrollIntoView({ block: "start" });
    viewer.select(key);
    viewer.states.get(key)?.focus({ preventScroll: true });
    viewer.reveal(key);
  }

  for (const row of document.querySelectorAll(".transitions tr[data-state]")) {
    row.addEventListener("click", () => goTo(row.dataset.state));
  }
  for (const button of document.querySelectorAll(".findings .goto")) {
    button.addEventListener("click", () => {
      if (button.dataset.state) {
        goTo(button.dataset.state);
      } else {
        document.getElementById(button.dataset.machine).scrollIntoView({ block: "start" });
      }
    });
  }

  const ruleFilter = document.getElementById("rule-filter");
  const severityFilter = document.getElementById("severity-filter");
  const shown = document.getElementById("findings-shown");
  function filterFindings() {
    const rows = document.querySelectorAll(".findings tbody tr");
    let count = 0;
    for (const row of rows) {
      const ruleShown = !ruleFilter.value || row.dataset.rule === ruleFilter.value;
      const visible = ruleShown && (!severityFilter.value || row.dataset.severity === severityFilter.value);
      row.hidden = !visible;
      count += visible ? 1 : 0;
    }
    shown.textContent = `${count} of ${rows.length} shown`;
  }
  ruleFilter.addEventListener("change", filterFindings);
  severityFilter.addEventListener("change", filterFindings);
  window.addEventListener("resize", () => viewers.forEach((viewer) => viewer.svg && !viewer.focusing && viewer.fit()));
})();
