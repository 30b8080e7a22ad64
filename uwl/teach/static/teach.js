// The teaching page: draws the session the server sends, sends the person's clicks.
"use strict";
const canvas = document.getElementById("map");
const ctx = canvas.getContext("2d");
const $ = (id) => document.getElementById(id);
let hello = null, state = null;
const ws = new WebSocket(`ws://${location.host}/ws`);

// the person's frame: +x (ahead) is up the screen, +y (their left) is left
function toScreen(p) {
  const half = hello.map_high[0];
  const s = canvas.width / (2 * half);
  return [canvas.width / 2 - p[1] * s, canvas.height / 2 - p[0] * s];
}

function draw() {
  if (!hello || !state) return;
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  // outside the allowed region: grey
  ctx.fillStyle = "#ddd";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const a = toScreen([hello.region_high[0], hello.region_high[1]]);
  const b = toScreen([hello.region_low[0], hello.region_low[1]]);
  ctx.fillStyle = "#fff";
  ctx.fillRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
  // the person, facing up
  const o = toScreen([0, 0]);
  ctx.fillStyle = "#333";
  ctx.beginPath(); ctx.arc(o[0], o[1], 12, 0, 2 * Math.PI); ctx.fill();
  ctx.beginPath(); ctx.moveTo(o[0], o[1] - 26); ctx.lineTo(o[0] - 7, o[1] - 12);
  ctx.lineTo(o[0] + 7, o[1] - 12); ctx.closePath(); ctx.fill();
  if ($("show-trace").checked && state.trace.length > 1) {
    ctx.strokeStyle = "#7aa6d6"; ctx.lineWidth = 1.5; ctx.beginPath();
    state.trace.forEach((p, i) => { const q = toScreen(p); i ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1]); });
    ctx.stroke();
  }
  const r = toScreen(state.robot);
  if (state.move) {  // the move just made, the one a click comments on
    const from = toScreen([state.robot[0] - state.move[0], state.robot[1] - state.move[1]]);
    ctx.strokeStyle = "#e08a00"; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(from[0], from[1]); ctx.lineTo(r[0], r[1]); ctx.stroke();
  }
  ctx.fillStyle = state.commented ? "#2a9d3a" : "#d62728";
  ctx.beginPath(); ctx.arc(r[0], r[1], 10, 0, 2 * Math.PI); ctx.fill();
}

function show(s) {
  state = s;
  $("walk").textContent = s.walk;
  $("step").textContent = `${s.walk_step} of ${s.walk_steps}`;
  $("pace").textContent = `${s.pace} steps/s`;
  $("rewarding").textContent = s.rewarding;
  $("penalising").textContent = s.penalising;
  $("rate").textContent = s.steps ? s.per_100.comments.toFixed(1) : "-";
  $("learner-step").textContent = s.learner_step;
  $("play").textContent = s.paused ? "Play" : "Pause";
  document.body.dataset.learnerStep = s.learner_step;
  document.body.dataset.paused = s.paused;
  draw();
}

function summary(m) {
  const t = m.stats, p = t.per_100, q = t.thesis_per_100;
  $("stats").innerHTML =
    "<tr><th></th><th>you</th><th>the thesis's users</th></tr>" +
    ["comments", "rewarding", "penalising"].map((k) =>
      `<tr><th>${k} per 100 steps</th><td>${p[k].toFixed(1)}</td><td>${q[k].toFixed(1)}</td></tr>`).join("") +
    `<tr><th>steps</th><td>${t.steps}</td><td></td></tr>`;
  $("figures").innerHTML = m.figures.map((f) =>
    `<img src="/figures/${f}?t=${Date.now()}" alt="${f}">`).join("");
  $("summary").hidden = false;
}

// a warning that holds only while its cause lasts (a flood) comes with when to clear it
let clearing = null;
function warn(m) {
  $("error").textContent = m.message;
  clearTimeout(clearing);
  if (m.clear_after_s) {
    clearing = setTimeout(() => {
      if ($("error").textContent === m.message) $("error").textContent = "";
    }, 1000 * m.clear_after_s);
  }
}

ws.onmessage = (ev) => {
  const m = JSON.parse(ev.data);
  if (m.type === "hello") hello = m;
  else if (m.type === "state") show(m);
  else if (m.type === "error") warn(m);
  else if (m.type === "ack") {
    $("error").textContent = "";
    $("last").textContent = `${m.value > 0 ? "rewarded" : "penalised"} step ${m.step}`;
  } else if (m.type === "summary") summary(m);
};
ws.onclose = () => { $("error").textContent = "the server has gone: start uwl teach again"; };

const send = (m) => ws.readyState === WebSocket.OPEN && ws.send(JSON.stringify(m));
canvas.addEventListener("click", (e) => { e.preventDefault(); send({type: "click", value: -1}); });
canvas.addEventListener("contextmenu", (e) => { e.preventDefault(); send({type: "click", value: 1}); });
document.addEventListener("keydown", (e) => {
  if (e.key === "r" || e.key === "R") send({type: "click", value: 1});
  else if (e.key === "p" || e.key === "P") send({type: "click", value: -1});
  else if (e.key === " ") { e.preventDefault(); send({type: state && state.paused ? "play" : "pause"}); }
});
$("play").onclick = () => send({type: state && state.paused ? "play" : "pause"});
$("slower").onclick = () => state && send({type: "pace", value: Math.max(hello.pace_range[0], state.pace / 2)});
$("faster").onclick = () => state && send({type: "pace", value: Math.min(hello.pace_range[1], state.pace * 2)});
$("new-start").onclick = () => send({type: "new_start"});
$("satisfied").onclick = () => send({type: "satisfied"});
$("show-trace").onchange = draw;
// for tests: send any text, as a misbehaving page would
window.uwlSendRaw = (text) => ws.send(text);
