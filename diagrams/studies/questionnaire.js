// The questionnaire of `incapability study make` (see questionnaire.py).
// Plain ES2017, no libraries; the study's data is the JSON in the element
// #study-config. The assignment rule mirrors assignment.py exactly.
//
// The procedure is the paper's (Sec. 7): per task, the goal block on its
// own screen (the cause statements are not in the page yet), then the
// cause block, then the perception block that compares the robots; there
// is no way back. A screen's questions stay disabled until its video has
// played to its end once; a ranking counts only once it was touched or
// explicitly kept. Everything answered (and every draft) is kept in
// localStorage, so a reload resumes where the participant was, until the
// answers are submitted.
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
  const n = tasks.length, c = conditions.length;
  let shown;
  if (CONFIG.every_task) {
    const square = williamsSquare(n);
    shown = square[k % square.length].map((i) => [i, conditions[(k + i) % c]]);
  } else {
    shown = [[k % n, conditions[Math.floor(k / n) % c]]];
  }
  const blocks = shown.map(([i, condition]) => {
    const task = tasks[i];
    const q = CONFIG.questions[task];
    return {
      task: task,
      condition: condition,
      goal_order: shuffle(q.goals.length, fnv1a(pid + "|" + task + "|goal")),
      cause_order: shuffle(
        q.causes.length, fnv1a(pid + "|" + task + "|cause")),
      rated_conditions: [condition].concat(
        conditions.filter((x) => x !== condition)),
    };
  });
  return { pid: pid, blocks: blocks };
}
window.studyAssign = assign;

// ---- Answers, CSV and the stored state ----
const STORE = "incapability-study|" + CONFIG.study_id + "|";
let state = null;

function save() {
  try {
    window.localStorage.setItem(STORE + state.pid, JSON.stringify(state));
    window.localStorage.setItem(STORE + "current", state.pid);
  } catch (e) {
    // Storage full or disabled: the study still runs, without resume.
  }
}

function load(pid) {
  try {
    const text = window.localStorage.getItem(STORE + pid);
    return text ? JSON.parse(text) : null;
  } catch (e) {
    return null;
  }
}

function forget() {
  try {
    window.localStorage.removeItem(STORE + state.pid);
    window.localStorage.removeItem(STORE + "current");
  } catch (e) {
    // Nothing stored.
  }
}

function csvCell(value) {
  const s = value === null || value === undefined ? "" : String(value);
  return /[",\r\n]/.test(s) ? '"' + s.replace(/"/g, '""') + '"' : s;
}

function toCsv() {
  const lines = [COLUMNS.join(",")];
  for (const r of state.rows) {
    lines.push(COLUMNS.map((c) => csvCell(r[c])).join(","));
  }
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

function draft(key) {
  return state.drafts[key];
}

function setDraft(key, value) {
  state.drafts[key] = value;
  save();
}

// A video whose questions (the fieldset `gate`) open once it has played to
// its end; `key` remembers that across screens and reloads.
function video(src, label, key, gate) {
  const v = el("video", {
    controls: "", preload: "auto", src: src, "aria-label": label,
    playsinline: "",
  });
  const note = el("p", { class: "gate-note", text:
    "The questions open when the video has played to its end." });
  function open() {
    v.dataset.ended = "1";
    note.textContent = "";
    if (gate) gate.disabled = false;
  }
  v.dataset.ended = "0";
  if (gate) gate.disabled = true;
  if (state.ended[key]) {
    open();
  } else {
    v.addEventListener("ended", () => {
      state.ended[key] = true;
      save();
      open();
      announce("The video has ended; the questions are open.");
    });
  }
  return el("figure", {}, [v, el("figcaption", { text: label }), note]);
}

// A 5-point Likert item: a fieldset of radio buttons, its legend the
// statement; arrow keys move between the points (native radio groups).
function likert(name, statement, key) {
  const id = "q" + (++uid);
  const points = CONFIG.likert_labels.map((label, i) => {
    const input = el("input", {
      type: "radio", name: id, value: String(i + 1), id: id + "_" + (i + 1),
    });
    if (draft(key) === i + 1) input.checked = true;
    input.addEventListener("change", () => setDraft(key, i + 1));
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
  fieldset.missing = () => fieldset.value() === null;
  fieldset.problem = "Please answer every statement";
  return fieldset;
}

// A ranking: an ordered list; each entry has "move up" and "move down"
// buttons whose accessible names say which statement they move; focus
// stays on the pressed button, and the new position is announced. It
// counts as answered once an entry was moved or "Keep this order" pressed.
function ranking(name, heading, statements, order, key) {
  const saved = draft(key);
  const current = saved ? saved.order.slice() : order.slice();
  let touched = saved ? saved.touched : false;
  const list = el("ol", { class: "ranking", "data-name": name });
  const kept = el("span", { class: "kept", role: "status" });
  const keep = el("button", { type: "button", class: "keep",
    text: "Keep this order" });
  const group = el("fieldset", { class: "rank-group", "data-name": name }, [
    el("legend", { text: heading }), list, keep, kept,
  ]);
  function remember() {
    touched = true;
    group.dataset.touched = "1";
    kept.textContent = "Your order is recorded.";
    setDraft(key, { order: current.slice(), touched: true });
  }
  keep.addEventListener("click", remember);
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
    remember();
    announce(statements[item] + " is now at rank " + (to + 1) + " of " +
      current.length + ".");
  }
  render(null, 0);
  if (touched) {
    group.dataset.touched = "1";
    kept.textContent = "Your order is recorded.";
  }
  group.ranks = () => current.slice();
  group.missing = () => !touched;
  group.problem = "Please put the statements in order (move them, or " +
    "press \u201cKeep this order\u201d if the order shown is your answer)";
  return group;
}

function openQuestion(name, question, key) {
  const id = "q" + (++uid);
  const area = el("textarea", { id: id, rows: "2", cols: "60" });
  if (draft(key)) area.value = draft(key);
  area.addEventListener("input", () => setDraft(key, area.value));
  const wrap = el("div", { class: "open", "data-name": name }, [
    el("label", { for: id, text: question }), area,
  ]);
  wrap.value = () => area.value;
  wrap.missing = () => area.value.trim() === "";
  wrap.problem = "Please answer in your own words";
  return wrap;
}

function nextButton(text, onNext, controls) {
  const error = el("p", { class: "error", role: "alert" });
  const button = el("button", { type: "submit", class: "next", text: text });
  const form = el("form", { novalidate: "" });
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const closed = app.querySelector("fieldset.questions:disabled");
    if (closed) {
      error.textContent = "Please watch the video to its end first.";
      return;
    }
    const missing = controls.filter((f) => f.missing());
    if (missing.length) {
      error.textContent = missing[0].problem + " (" + missing.length +
        " left).";
      const focus = missing[0].querySelector("input, textarea, button");
      if (focus) focus.focus();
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

// The answered screen's rows are stored, the screen counter advances and
// the next screen is shown: there is no way back.
function commit(newRows) {
  state.rows = state.rows.concat(newRows);
  state.screen += 1;
  state.drafts = {};
  state.shown = null;
  save();
  route();
}

function shownTime() {
  if (!state.shown) {
    state.shown = now();
    save();
  }
  return state.shown;
}

function blockBase(b, block) {
  return {
    pid: state.pid, block: b, task: block.task, condition: block.condition,
    rated_condition: block.condition, t_shown: shownTime(),
  };
}

function ratings(name, statements, order, prefix) {
  return order.map((i, pos) => {
    const f = likert(name, statements[i], prefix + i);
    f.item = i;
    f.position = pos + 1;
    f.dataset.item = String(i);
    return f;
  });
}

function attentionCheck(page) {
  const [text, expected] = CONFIG.attention_checks[page];
  const f = likert("attention", text, "attention|" + page);
  f.dataset.item = page;
  f.check = page;
  f.expected = expected;
  return f;
}

// kind is "goal" or "cause": the open-ended question, a rating of each
// statement and a ranking, about the one video of the block.
function recognitionScreen(b, kind) {
  const block = state.assignment.blocks[b];
  const q = CONFIG.questions[block.task];
  const statements = kind === "goal" ? q.goals : q.causes;
  const order = kind === "goal" ? block.goal_order : block.cause_order;
  const base = blockBase(b, block);
  const gate = el("fieldset", { class: "questions" });
  const clip = video(CONFIG.videos[block.task][block.condition],
    "Video " + (b + 1) + " of " + state.assignment.blocks.length,
    b + "|" + block.condition, gate);
  const text = openQuestion(kind + "_text", kind === "goal"
    ? "In your own words, what was the robot trying to do?"
    : "In your own words, why could the robot not do it?", kind + "_text");
  const rated = ratings(kind + "_rating", statements, order, kind + "|");
  const items = rated.slice();
  const check = kind === "cause" ? attentionCheck("cause") : null;
  if (check) items.splice(Math.min(2, items.length), 0, check);
  const rank = ranking(kind + "_rank", kind === "goal"
    ? "Rank the statements, the best description of the robot's goal first."
    : "Rank the causes, the most likely first.",
  statements, order, kind + "_rank");
  gate.replaceChildren(...[
    el("legend", { class: "visually-hidden", text: "Questions" }), text,
    el("h3", { text: kind === "goal"
      ? "How well does each statement describe what the robot was trying to do?"
      : "How well does each statement describe why the robot could not do it?",
    }),
  ].concat(items, [rank]));
  const form = nextButton("Next", () => {
    const rows = [];
    const add = (extra) => rows.push(Object.assign({}, base,
      { t_answered: now() }, extra));
    if (kind === "goal") add({ question: "video_ended", value: 1 });
    add({ question: kind + "_text", value: text.value() });
    rated.forEach((f) => add({
      question: kind + "_rating", item_index: f.item, item: statements[f.item],
      shown_position: f.position, value: f.value(),
    }));
    if (check) {
      add({ question: "attention", item: check.check,
        item_index: check.expected, value: check.value() });
    }
    rank.ranks().forEach((item, pos) => add({
      question: kind + "_rank", item_index: item, item: statements[item],
      shown_position: order.indexOf(item) + 1, value: pos + 1,
    }));
    commit(rows);
  }, [text].concat(items, [rank]));
  showScreen(el("section", { class: kind, "data-task": block.task,
    "data-condition": block.condition }, [
    el("h2", { text: "Video " + (b + 1) + " of " +
      state.assignment.blocks.length + (kind === "goal"
      ? ": what was the robot trying to do?"
      : ": why could the robot not do it?") }),
    el("p", { text: kind === "goal"
      ? "Watch the robot, then answer the questions below."
      : "The same robot again. Answer the questions below; you may watch " +
        "the video again." }),
    clip, gate, form,
  ]));
}

function perceptionScreen(b) {
  const block = state.assignment.blocks[b];
  const q = CONFIG.questions[block.task];
  const base = blockBase(b, block);
  const robots = block.rated_conditions;
  const names = robots.map((_, r) => "Robot " + String.fromCharCode(65 + r));
  const children = [
    el("h2", { text: "Video " + (b + 1) + ": compare the robots" }),
    el("p", { text: robots.length > 1
      ? names[0] + " is the robot you just saw. " + names.slice(1).join(", ") +
        " tried the same task. Watch each robot, then rate it."
      : "Rate the robot you just saw." }),
  ];
  const controls = [];
  robots.forEach((c, r) => {
    const gate = el("fieldset", { class: "questions", "data-robot": c }, [
      el("legend", { text: names[r] }),
    ]);
    const clip = video(CONFIG.videos[block.task][c], names[r],
      b + "|" + c, gate);
    q.perception.forEach(([, text], i) => {
      const f = likert("perception", names[r] + ": " + text,
        "perception|" + c + "|" + i);
      f.item = i;
      f.robot = c;
      f.dataset.item = String(i);
      f.dataset.robot = c;
      controls.push(f);
      gate.appendChild(f);
      if (r === 0 && i === 2) {
        const check = attentionCheck("perception");
        controls.push(check);
        gate.appendChild(check);
      }
    });
    children.push(el("h3", { text: names[r] }), clip, gate);
  });
  const last = b + 1 >= state.assignment.blocks.length;
  children.push(nextButton(last ? "Finish" : "Next video", () => {
    const rows = [];
    const add = (extra) => rows.push(Object.assign({}, base,
      { t_answered: now() }, extra));
    robots.forEach((c, r) => {
      if (r > 0) add({ rated_condition: c, question: "video_ended", value: 1 });
    });
    controls.forEach((f) => {
      if (f.check) {
        add({ question: "attention", item: f.check, item_index: f.expected,
          value: f.value() });
      } else {
        add({ rated_condition: f.robot, question: "perception",
          item_index: f.item, item: q.perception[f.item][0],
          shown_position: f.item + 1, value: f.value() });
      }
    });
    commit(rows);
  }, controls));
  showScreen(el("section", { class: "perception", "data-task": block.task },
    children));
}

function endScreen() {
  state.done = true;
  save();
  const csv = toCsv();
  const url = URL.createObjectURL(new Blob([csv], { type: "text/csv" }));
  const link = el("a", {
    href: url, download: "responses_" + state.pid + ".csv",
    id: "download", text: "Download your answers (CSV)",
  });
  const sent = el("p", { id: "post-status", role: "status" });
  const what = CONFIG.end_instructions || (CONFIG.post_url
    ? "Your answers are being sent to the researcher. Please keep this " +
      "tab open until the message below says they were received."
    : "Please download your answers with the link below and send the " +
      "file to the researcher as they asked you to (for example, attach " +
      "it to an e-mail). Then you may close this tab.");
  showScreen(el("section", { class: "end" }, [
    el("h2", { text: "Thank you!" }),
    el("p", { id: "end-instructions", text: what }),
    el("p", {}, [link]), sent,
  ]));
  if (CONFIG.post_url) {
    // text/plain keeps the request "simple" (no CORS preflight).
    sent.textContent = "Sending your answers\u2026";
    fetch(CONFIG.post_url, {
      method: "POST", headers: { "Content-Type": "text/plain" }, body: csv,
    }).then((r) => {
      if (!r.ok && r.status !== 409) {
        sent.textContent = "Sending failed (" + r.status + "); please " +
          "download your answers and send the file to the researcher.";
        return;
      }
      forget();
      document.body.dataset.sent = "1";
      if (CONFIG.completion_url) {
        sent.textContent = "Your answers were received. Taking you back to " +
          "the study platform\u2026";
        window.location.assign(CONFIG.completion_url);
      } else {
        sent.textContent = "Your answers were received. You may close " +
          "this tab.";
      }
    }).catch(() => {
      sent.textContent = "Sending failed; please download your answers " +
        "and send the file to the researcher.";
    });
  }
  document.body.dataset.done = "1";
}

// The screens in order: goal, cause, perception per block, then the end.
function route() {
  const n = state.assignment.blocks.length;
  const s = state.screen;
  document.body.dataset.screen = String(s);
  if (s >= 3 * n) {
    endScreen();
  } else if (s % 3 === 0) {
    recognitionScreen(Math.floor(s / 3), "goal");
  } else if (s % 3 === 1) {
    recognitionScreen(Math.floor(s / 3), "cause");
  } else {
    perceptionScreen(Math.floor(s / 3));
  }
}

function start(pid, params) {
  const assignment = assign(pid);
  state = load(pid);
  if (!state) {
    state = { pid: pid, screen: 0, rows: [], drafts: {}, ended: {},
      shown: null, done: false };
    const meta = (item, value) => state.rows.push({
      pid: pid, question: "meta", item: item, value: value, t_shown: now(),
    });
    meta("started", now());
    for (const [item, value] of Object.entries(params)) meta(item, value);
  }
  state.assignment = assignment;
  save();
  document.body.dataset.pid = pid;
  route();
}

// URL parameters recorded with the answers (Prolific's three ids).
const PARAMETERS = ["PROLIFIC_PID", "STUDY_ID", "SESSION_ID"];

function intro() {
  const query = new URLSearchParams(window.location.search);
  const params = {};
  for (const name of PARAMETERS) {
    const value = query.get(name);
    if (value) params[name.toLowerCase()] = value.slice(0, 64);
  }
  let pid = query.get("pid") || query.get("PROLIFIC_PID");
  if (!pid) {
    try {
      pid = window.localStorage.getItem(STORE + "current");
    } catch (e) {
      pid = null;
    }
  }
  if (pid && PID_PATTERN.test(pid) && load(pid)) {
    start(pid, params);
    return;
  }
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
    start(input.value, params);
  });
  const tasks = CONFIG.every_task ? CONFIG.tasks.length : 1;
  const videos = tasks * CONFIG.conditions.length;
  showScreen(el("section", { class: "intro" }, [
    el("h2", { text: CONFIG.title }),
    el("p", { id: "intro-count", text: "You will watch " + videos + " short " +
      (videos === 1 ? "video" : "videos") + " of a robot (" + tasks + " " +
      (tasks === 1 ? "task" : "tasks") + ") and answer questions about " +
      "them. Each video must play to its end before its questions open. " +
      "Once you move on you cannot go back." }),
    form,
  ]));
}

intro();
