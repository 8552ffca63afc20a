// The questionnaire of `incapability study make` (see questionnaire.py).
// Plain ES2017, no libraries; the study's data is the JSON in the element
// #study-config. The assignment rule mirrors assignment.py exactly.
"use strict";

const CONFIG = JSON.parse(document.getElementById("study-config").textContent);
const PID_PATTERN = /^[A-Za-z0-9_-]{1,64}$/;
const COLUMNS = [
  "pid", "block", "task", "condition", "rated_condition", "question",
  "item_index", "item", "shown_position", "value", "t_shown", "t_answered",
];

// ---- Assignment (the same as assignment.py) ----
function fnv1a(text) {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h >>> 0;
}

function mulberry32(seed) {
  let a = seed >>> 0;
  return function () {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a) >>> 0;
    t = ((t + Math.imul(t ^ (t >>> 7), 61 | t)) >>> 0) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function shuffle(n, seed) {
  const order = [...Array(n).keys()];
  const rng = mulberry32(seed);
  for (let i = n - 1; i > 0; i--) {
    const j = Math.floor(rng() * (i + 1));
    [order[i], order[j]] = [order[j], order[i]];
  }
  return order;
}

function williamsSquare(n) {
  const first = [0];
  let low = 1, high = n - 1;
  while (first.length < n) {
    first.push(low++);
    if (first.length < n) first.push(high--);
  }
  const rows = [];
  for (let r = 0; r < n; r++) rows.push(first.map((v) => (v + r) % n));
  if (n % 2 === 1 && n > 1) {
    for (let r = 0; r < n; r++) rows.push(rows[r].slice().reverse());
  }
  return rows;
}

function pidNumber(pid) {
  if (/^[0-9]+$/.test(pid) && Number(pid) < 2 ** 31) return Number(pid);
  return fnv1a(pid);
}

function assign(pid) {
  if (!PID_PATTERN.test(pid)) throw new Error("bad participant id " + pid);
  const k = pidNumber(pid);
  const tasks = CONFIG.tasks, conditions = CONFIG.conditions;
  const square = williamsSquare(tasks.length);
  const row = square[k % square.length];
  const blocks = row.map((i) => {
    const task = tasks[i];
    const condition = conditions[(k + i) % conditions.length];
    const q = CONFIG.questions[task];
    return {
      task: task,
      condition: condition,
      goal_order: shuffle(q.goals.length, fnv1a(pid + "|" + task + "|goal")),
      cause_order: shuffle(
        q.causes.length, fnv1a(pid + "|" + task + "|cause")),
      rated_conditions: [condition].concat(
        conditions.filter((c) => c !== condition)),
    };
  });
  return { pid: pid, blocks: blocks };
}
window.studyAssign = assign;

// ---- Answers and CSV ----
const rows = [];

function csvCell(value) {
  const s = value === null || value === undefined ? "" : String(value);
  return /[",\r\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
}

function toCsv() {
  const lines = [COLUMNS.join(",")];
  for (const r of rows) lines.push(COLUMNS.map((c) => csvCell(r[c])).join(","));
  return lines.join("\r\n") + "\r\n";
}
window.studyCsv = toCsv;

// ---- Small DOM helpers ----
const app = document.getElementById("app");
const status = document.getElementById("status");
let uid = 0;

function el(tag, attrs, children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "text") node.textContent = v;
    else node.setAttribute(k, v);
  }
  for (const c of children || []) node.appendChild(c);
  return node;
}

function announce(text) {
  status.textContent = "";
  window.setTimeout(() => { status.textContent = text; }, 20);
}

function showScreen(section) {
  app.replaceChildren(section);
  const heading = section.querySelector("h2");
  if (heading) {
    heading.setAttribute("tabindex", "-1");
    heading.focus();
  }
  window.scrollTo(0, 0);
}

function video(src, label) {
  const v = el("video", {
    controls: "", preload: "metadata", src: src, "aria-label": label,
    playsinline: "",
  });
  v.dataset.ended = "0";
  v.addEventListener("ended", () => { v.dataset.ended = "1"; });
  return el("figure", {}, [v, el("figcaption", { text: label })]);
}

// A 5-point Likert item: a fieldset of radio buttons, its legend the
// statement; arrow keys move between the points (native radio groups).
function likert(name, statement) {
  const id = "q" + (++uid);
  const points = CONFIG.likert_labels.map((label, i) => {
    const input = el("input", {
      type: "radio", name: id, value: String(i + 1), id: id + "_" + (i + 1),
    });
    return el("label", { for: id + "_" + (i + 1), class: "point" }, [
      input, el("span", { text: " " + (i + 1) + " " + label }),
    ]);
  });
  const fieldset = el("fieldset", { class: "likert", "data-name": name }, [
    el("legend", { text: statement }),
  ].concat(points));
  fieldset.value = () => {
    const checked = fieldset.querySelector("input:checked");
    return checked ? Number(checked.value) : null;
  };
  return fieldset;
}

// A ranking: an ordered list; each entry has "move up" and "move down"
// buttons whose accessible names say which statement they move; focus
// stays on the pressed button, and the new position is announced.
function ranking(name, heading, statements, order) {
  const current = order.slice();
  const list = el("ol", { class: "ranking", "data-name": name });
  const group = el("fieldset", { class: "rank-group" }, [
    el("legend", { text: heading }), list,
  ]);
  function render(focusIndex, focusDirection) {
    list.replaceChildren();
    current.forEach((item, pos) => {
      const text = statements[item];
      const up = el("button", {
        type: "button", class: "up", "data-item": String(item),
        "aria-label": "Move up: " + text, text: "\u2191 Move up",
      });
      const down = el("button", {
        type: "button", class: "down", "data-item": String(item),
        "aria-label": "Move down: " + text, text: "\u2193 Move down",
      });
      if (pos === 0) up.setAttribute("aria-disabled", "true");
      if (pos === current.length - 1) down.setAttribute("aria-disabled", "true");
      up.addEventListener("click", () => move(pos, -1));
      down.addEventListener("click", () => move(pos, +1));
      const li = el("li", { "data-item": String(item) }, [
        el("span", { class: "statement", text: text }), up, down,
      ]);
      list.appendChild(li);
      if (item === focusIndex) (focusDirection < 0 ? up : down).focus();
    });
  }
  function move(pos, step) {
    const to = pos + step;
    if (to < 0 || to >= current.length) return;
    const item = current[pos];
    current.splice(pos, 1);
    current.splice(to, 0, item);
    render(item, step);
    announce(statements[item] + " is now at rank " + (to + 1) + " of " +
      current.length + ".");
  }
  render(null, 0);
  group.ranks = () => current.slice();
  return group;
}

function openQuestion(name, question) {
  const id = "q" + (++uid);
  const area = el("textarea", { id: id, rows: "2", cols: "60" });
  const wrap = el("div", { class: "open", "data-name": name }, [
    el("label", { for: id, text: question }), area,
  ]);
  wrap.value = () => area.value;
  return wrap;
}

function nextButton(text, onNext, fieldsets) {
  const error = el("p", { class: "error", role: "alert" });
  const button = el("button", { type: "submit", class: "next", text: text });
  const form = el("form", { novalidate: "" });
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const missing = fieldsets.filter((f) => f.value() === null);
    if (missing.length) {
      error.textContent = "Please answer every statement (" + missing.length +
        " left).";
      missing[0].querySelector("input").focus();
      return;
    }
    onNext();
  });
  form.appendChild(error);
  form.appendChild(button);
  return form;
}

// ---- Screens ----
function now() { return new Date().toISOString(); }

function blockScreen(assignment, b, onDone) {
  const block = assignment.blocks[b];
  const q = CONFIG.questions[block.task];
  const tShown = now();
  const clip = video(CONFIG.videos[block.task][block.condition],
    "Video " + (b + 1) + " of " + assignment.blocks.length);
  const goalText = openQuestion("goal_text",
    "In your own words, what was the robot trying to do?");
  const causeText = openQuestion("cause_text",
    "In your own words, why could the robot not do it?");
  const goalRatings = block.goal_order.map((i) => likert("goal_rating", q.goals[i]));
  goalRatings.forEach((f, pos) => {
    f.item = block.goal_order[pos];
    f.dataset.item = String(f.item);
  });
  const causeRatings = block.cause_order.map((i) => likert("cause_rating", q.causes[i]));
  causeRatings.forEach((f, pos) => {
    f.item = block.cause_order[pos];
    f.dataset.item = String(f.item);
  });
  const goalRank = ranking("goal_rank",
    "What is the robot trying to do? Rank the statements, best description " +
    "first.", q.goals, block.goal_order);
  const causeRank = ranking("cause_rank",
    "Why can't it do it? Rank the causes, most likely first.",
    q.causes, block.cause_order);
  const all = goalRatings.concat(causeRatings);
  const form = nextButton("Next", () => {
    const tAnswered = now();
    const base = {
      pid: assignment.pid, block: b, task: block.task,
      condition: block.condition, rated_condition: block.condition,
      t_shown: tShown, t_answered: tAnswered,
    };
    const add = (extra) => rows.push(Object.assign({}, base, extra));
    add({ question: "video_ended", value: clip.querySelector("video").dataset.ended });
    add({ question: "goal_text", value: goalText.value() });
    add({ question: "cause_text", value: causeText.value() });
    const rated = (list, question, statements, order) => list.forEach((f) => {
      add({
        question: question, item_index: f.item, item: statements[f.item],
        shown_position: order.indexOf(f.item) + 1, value: f.value(),
      });
    });
    rated(goalRatings, "goal_rating", q.goals, block.goal_order);
    rated(causeRatings, "cause_rating", q.causes, block.cause_order);
    const ranked = (group, question, statements, order) =>
      group.ranks().forEach((item, pos) => {
        add({
          question: question, item_index: item, item: statements[item],
          shown_position: order.indexOf(item) + 1, value: pos + 1,
        });
      });
    ranked(goalRank, "goal_rank", q.goals, block.goal_order);
    ranked(causeRank, "cause_rank", q.causes, block.cause_order);
    perceptionScreen(assignment, b, onDone);
  }, all);
  showScreen(el("section", { class: "block", "data-task": block.task,
    "data-condition": block.condition }, [
    el("h2", { text: "Video " + (b + 1) + " of " + assignment.blocks.length }),
    el("p", { text: "Watch the robot, then answer the questions below." }),
    clip, goalText,
    el("h3", { text: "How well does each statement describe the robot's goal?" }),
  ].concat(goalRatings, [goalRank, causeText,
    el("h3", { text: "How well does each statement describe why it failed?" }),
  ], causeRatings, [causeRank, form])));
}

function perceptionScreen(assignment, b, onDone) {
  const block = assignment.blocks[b];
  const q = CONFIG.questions[block.task];
  const tShown = now();
  const robots = block.rated_conditions;
  const names = robots.map((_, r) => "Robot " + String.fromCharCode(65 + r));
  const children = [
    el("h2", { text: "Video " + (b + 1) + ": compare the robots" }),
    el("p", { text: robots.length > 1
      ? names[0] + " is the robot you just saw. " + names.slice(1).join(", ") +
        " tried the same task. Rate each robot."
      : "Rate the robot you just saw." }),
  ];
  const clips = [];
  const fieldsets = [];
  robots.forEach((c, r) => {
    const clip = video(CONFIG.videos[block.task][c], names[r]);
    clips.push(clip);
    children.push(el("h3", { text: names[r] }), clip);
    q.perception.forEach(([id, text], i) => {
      const f = likert("perception", names[r] + ": " + text);
      f.item = i;
      f.robot = c;
      f.dataset.item = String(i);
      f.dataset.robot = c;
      fieldsets.push(f);
      children.push(f);
    });
  });
  children.push(nextButton(
    b + 1 < assignment.blocks.length ? "Next video" : "Finish", () => {
      const tAnswered = now();
      const base = {
        pid: assignment.pid, block: b, task: block.task,
        condition: block.condition, t_shown: tShown, t_answered: tAnswered,
      };
      robots.forEach((c, r) => {
        if (r === 0) return;
        rows.push(Object.assign({}, base, { rated_condition: c,
          question: "video_ended",
          value: clips[r].querySelector("video").dataset.ended }));
      });
      fieldsets.forEach((f) => rows.push(Object.assign({}, base, {
        rated_condition: f.robot, question: "perception", item_index: f.item,
        item: q.perception[f.item][0], shown_position: f.item + 1,
        value: f.value(),
      })));
      if (b + 1 < assignment.blocks.length) {
        blockScreen(assignment, b + 1, onDone);
      } else {
        onDone();
      }
    }, fieldsets));
  showScreen(el("section", { class: "perception" }, children));
}

function endScreen(assignment) {
  const csv = toCsv();
  const url = URL.createObjectURL(new Blob([csv], { type: "text/csv" }));
  const link = el("a", {
    href: url, download: "responses_" + assignment.pid + ".csv",
    id: "download", text: "Download your answers (CSV)",
  });
  const sent = el("p", { id: "post-status", role: "status" });
  showScreen(el("section", { class: "end" }, [
    el("h2", { text: "Thank you!" }),
    el("p", { text: "Your answers are ready." }), el("p", {}, [link]), sent,
  ]));
  if (CONFIG.post_url) {
    // text/plain keeps the request "simple" (no CORS preflight).
    sent.textContent = "Sending your answers\u2026";
    fetch(CONFIG.post_url, {
      method: "POST", headers: { "Content-Type": "text/plain" }, body: csv,
    }).then((r) => {
      sent.textContent = r.ok ? "Your answers were sent."
        : "Sending failed (" + r.status + "); please download them.";
    }).catch(() => {
      sent.textContent = "Sending failed; please download your answers.";
    });
  }
  document.body.dataset.done = "1";
}

function start(pid) {
  const assignment = assign(pid);
  document.body.dataset.pid = pid;
  blockScreen(assignment, 0, () => endScreen(assignment));
}

function intro() {
  const pid = new URLSearchParams(window.location.search).get("pid");
  const id = "pid-input";
  const input = el("input", { id: id, type: "text", autocomplete: "off",
    pattern: "[A-Za-z0-9_-]{1,64}" });
  if (pid) input.value = pid;
  const error = el("p", { class: "error", role: "alert" });
  const form = el("form", { novalidate: "" }, [
    el("label", { for: id, text: "Participant id" }), input, error,
    el("button", { type: "submit", class: "next", text: "Start" }),
  ]);
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    if (!PID_PATTERN.test(input.value)) {
      error.textContent = "The id is 1 to 64 letters, digits, _ or -.";
      input.focus();
      return;
    }
    start(input.value);
  });
  showScreen(el("section", { class: "intro" }, [
    el("h2", { text: CONFIG.title }),
    el("p", { text: "You will watch " + CONFIG.tasks.length +
      " short video(s) of a robot and answer questions about each." }),
    form,
  ]));
}

intro();
