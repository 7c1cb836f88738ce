// twotail explorer: the page's script. Every number it shows comes from
// the server, which answers through the twotail library; this script only
// draws, and sends the view (robot file, beam theory, grid) as it changes.
"use strict";

const UNITS = [["_a_m2", "A m²"], ["_kg_m3", "kg/m³"], ["_pa_s", "Pa s"], ["_um", "µm"], ["_pa", "Pa"],
  ["_mt", "mT"], ["_rad", "rad"], ["_hz", "Hz"]];
const GROUPS = [["tails", "Tails"], ["head", "Head"], ["fluid", "Fluid and wall"], ["drive", "Drive"]];
const $ = (id) => document.getElementById(id);
const client = (crypto.randomUUID ? crypto.randomUUID() : String(Math.random()).slice(2));

// What the page holds; window.twotail is read by the browser tests and the
// redraw benchmark (draws: latency from the input event to the drawn map).
const state = { start: null, robot: null, beam: "timoshenko-rayleigh", map: null, point: null,
  design: null, inflight: {}, inputAt: 0, job: null };
window.twotail = { draws: [], state };

async function post(path, body, kind) {
  if (kind && state.inflight[kind]) state.inflight[kind].abort();
  const ctl = new AbortController();
  if (kind) state.inflight[kind] = ctl;
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" },
    body: JSON.stringify(Object.assign({ client }, body)), signal: ctl.signal });
  if (kind && state.inflight[kind] === ctl) delete state.inflight[kind];
  return r;
}

async function answer(r) {
  const text = await r.text();
  let body = null;
  try { body = JSON.parse(text); } catch (_) { body = null; }
  if (!r.ok || body === null) {
    const error = body && body.error ? body.error : { message: text || `HTTP ${r.status}`, setting: null };
    const e = new Error(error.message); e.setting = error.setting; e.status = r.status; throw e;
  }
  return body;
}

function view() {
  return { robot: state.robot, beam: state.beam, ratio: $("ratio").value.trim(), freq: $("freq").value.trim() };
}

// ---- errors beside their controls -------------------------------------
function clearErrors(scope) {
  document.querySelectorAll(".error").forEach((e) => { if (!scope || scope.includes(e.dataset.for)) e.textContent = ""; });
  document.querySelectorAll(".invalid").forEach((e) => e.classList.remove("invalid"));
  $("error-bar").hidden = true;
}

function showError(e, fallback) {
  if (e.name === "AbortError" || e.status === 409) return;
  // The library names a map's frequency `frequency_hz` where its sperm
  // number is too small: that is the grid's `freq`.
  const aliases = { frequency_hz: fallback === "point" ? "point" : "freq" };
  let setting = (e.setting || "").replace(/^--/, "").split(" ")[0];
  setting = aliases[setting] || setting;
  let slot = document.querySelector(`.error[data-for="${CSS.escape(setting)}"]`);
  if (!slot && /point|ratio x frequency|grid/.test(setting)) slot = document.querySelector('.error[data-for="grid"]');
  if (!slot) slot = document.querySelector(`.error[data-for="${fallback}"]`);
  if (slot) {
    slot.textContent = e.message;
    const input = slot.parentElement.querySelector("input");
    if (input) input.classList.add("invalid");
  } else {
    $("error-bar").textContent = e.message;
    $("error-bar").hidden = false;
  }
}

// ---- the robot panel --------------------------------------------------
function label(key) {
  for (const [suffix, unit] of UNITS) if (key.endsWith(suffix)) return `${key.slice(0, -suffix.length).replaceAll("_", " ")} (${unit})`;
  return key.replaceAll("_", " ");
}

function get(path) { const [s, k] = path.split("."); return state.robot[s] ? state.robot[s][k] : undefined; }

function set(path, value) {
  const [s, k] = path.split(".");
  state.robot[s] = state.robot[s] || {};
  if (value === undefined) delete state.robot[s][k]; else state.robot[s][k] = value;
}

function sliderScale(path, value) {
  if (path === "tails.poisson_ratio") return { lo: -0.9, hi: 0.49, log: false };
  if (path === "drive.swing_rad") return { lo: 0.01, hi: Math.PI / 2, log: false };
  const v = value > 0 ? value : 1;
  return { lo: v / 4, hi: v * 4, log: true };
}

function settingRow(s) {
  const key = s.path.split(".")[1];
  const row = document.createElement("div");
  row.className = "setting";
  row.dataset.path = s.path;
  const name = document.createElement("span");
  name.className = "name";
  name.textContent = label(key) + (s.path === "tails.ratio" ? " - the map's rows replace it" : "");
  name.title = s.path;
  row.append(name);
  if (s.path === "drive.band_hz") return bandRow(row, s);
  const input = document.createElement("input");
  input.type = "number"; input.step = "any"; input.id = "set-" + s.path;
  input.setAttribute("aria-label", s.path);
  row.append(input);
  const slider = document.createElement("input");
  slider.type = "range"; slider.min = 0; slider.max = 1000; slider.setAttribute("aria-label", s.path + " slider");
  row.append(slider);
  const range = document.createElement("span");
  range.className = "range";
  range.textContent = (s.optional ? "optional (empty: left out); " : "") + "valid " + s.range;
  row.append(range);
  const err = document.createElement("div");
  err.className = "error"; err.dataset.for = s.path;
  row.append(err);
  input.addEventListener("input", () => {
    const t = input.value.trim();
    if (t === "" && s.optional) set(s.path, undefined);
    else if (t !== "" && Number.isFinite(Number(t))) set(s.path, Number(t));
    else return;
    placeSlider(row, s.path);
    changed();
  });
  slider.addEventListener("input", () => {
    const sc = row.scale;
    const f = slider.value / 1000;
    let v = sc.log ? sc.lo * Math.pow(sc.hi / sc.lo, f) : sc.lo + (sc.hi - sc.lo) * f;
    v = Number(v.toPrecision(4));
    input.value = v;
    set(s.path, v);
    changed();
  });
  return row;
}

function bandRow(row, s) {
  const box = document.createElement("div");
  box.className = "row";
  for (const i of [0, 1]) {
    const input = document.createElement("input");
    input.type = "number"; input.step = "any"; input.id = `set-${s.path}-${i}`;
    input.setAttribute("aria-label", `${s.path} ${i ? "high" : "low"}`);
    input.addEventListener("input", () => {
      const band = (get(s.path) || [1, 20]).slice();
      band[i] = Number(input.value);
      if (Number.isFinite(band[i])) { set(s.path, band); changed(); }
    });
    box.append(input);
  }
  const err = document.createElement("div");
  err.className = "error"; err.dataset.for = s.path;
  row.append(box, err);
  return row;
}

function placeSlider(row, path) {
  const slider = row.querySelector("input[type=range]");
  if (!slider || !row.scale) return;
  const v = get(path);
  const sc = row.scale;
  if (v === undefined) return;
  const f = sc.log ? Math.log(v / sc.lo) / Math.log(sc.hi / sc.lo) : (v - sc.lo) / (sc.hi - sc.lo);
  slider.value = Math.round(1000 * Math.min(1, Math.max(0, f)));
}

function buildSettings() {
  const root = $("settings");
  root.textContent = "";
  for (const [section, title] of GROUPS) {
    const box = document.createElement("section");
    box.className = "box";
    const h = document.createElement("h2");
    h.textContent = title;
    box.append(h);
    for (const s of state.start.settings.filter((s) => s.path.startsWith(section + "."))) box.append(settingRow(s));
    root.append(box);
  }
}

function fillSettings() {
  for (const row of document.querySelectorAll(".setting")) {
    const path = row.dataset.path, v = get(path);
    if (path === "drive.band_hz") {
      [0, 1].forEach((i) => { $(`set-${path}-${i}`).value = v ? v[i] : ""; });
      continue;
    }
    row.querySelector("input[type=number]").value = v === undefined ? "" : v;
    row.classList.toggle("absent", v === undefined);
    const base = v === undefined ? (path.endsWith("wall_distance_um") ? 300 : get("tails.radius_um")) : v;
    row.scale = sliderScale(path, base);
    placeSlider(row, path);
  }
}

function loadRobot(doc) {
  state.robot = JSON.parse(JSON.stringify(doc));
  fillSettings();
  changed();
}

// ---- the map ----------------------------------------------------------
const PAD = { l: 58, r: 86, t: 12, b: 42 };

function niceTicks(lo, hi, n) {
  const span = hi - lo || 1, step0 = span / n, mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= step0);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) out.push(Number(v.toPrecision(10)));
  return out;
}

function colour(t) {
  // Diverging: blue (negative) - white - red (positive), t in [-1, 1].
  const a = Math.min(1, Math.abs(t));
  const end = t < 0 ? [33, 102, 172] : [178, 24, 43];
  return [0, 1, 2].map((i) => Math.round(247 + (end[i] - 247) * a));
}

function frame(ctx, W, H, xr, yr, xlabel, ylabel) {
  ctx.strokeStyle = "#444"; ctx.fillStyle = "#222"; ctx.lineWidth = 1; ctx.font = "12px system-ui, sans-serif";
  const X = (x) => PAD.l + (x - xr[0]) / (xr[1] - xr[0]) * (W - PAD.l - PAD.r);
  const Y = (y) => H - PAD.b - (y - yr[0]) / (yr[1] - yr[0]) * (H - PAD.t - PAD.b);
  ctx.strokeRect(PAD.l, PAD.t, W - PAD.l - PAD.r, H - PAD.t - PAD.b);
  ctx.textAlign = "center"; ctx.textBaseline = "top";
  for (const x of niceTicks(xr[0], xr[1], 8)) { ctx.fillText(String(x), X(x), H - PAD.b + 5); ctx.beginPath(); ctx.moveTo(X(x), H - PAD.b); ctx.lineTo(X(x), H - PAD.b + 4); ctx.stroke(); }
  ctx.fillText(xlabel, PAD.l + (W - PAD.l - PAD.r) / 2, H - 17);
  ctx.textAlign = "right"; ctx.textBaseline = "middle";
  for (const y of niceTicks(yr[0], yr[1], 6)) { ctx.fillText(String(y), PAD.l - 7, Y(y)); ctx.beginPath(); ctx.moveTo(PAD.l - 4, Y(y)); ctx.lineTo(PAD.l, Y(y)); ctx.stroke(); }
  ctx.save(); ctx.translate(14, PAD.t + (H - PAD.t - PAD.b) / 2); ctx.rotate(-Math.PI / 2); ctx.textAlign = "center"; ctx.fillText(ylabel, 0, 0); ctx.restore();
  return { X, Y };
}

function drawCurve(ctx, m, X, Y, colourText) {
  ctx.strokeStyle = colourText; ctx.fillStyle = colourText; ctx.lineWidth = 2;
  ctx.beginPath();
  let open = false;
  for (const row of m.reversals) {
    if (!row.reversal_hz.length) { open = false; continue; }
    const x = X(row.ratio), y = Y(row.reversal_hz[0]);
    if (open) ctx.lineTo(x, y); else ctx.moveTo(x, y);
    open = true;
    for (const f of row.reversal_hz.slice(1)) ctx.fillRect(x - 1.5, Y(f) - 1.5, 3, 3);
  }
  ctx.stroke();
}

function drawOverlays(ctx, X, Y, top) {
  const o = state.start.overlays;
  ctx.lineWidth = 1.5;
  if ($("show-fig2a").checked) for (const r of o.figure2a_model) {
    ctx.strokeStyle = "#111";
    if (r.reversal_hz === null) { tri(ctx, X(r.ratio), top, "#111", false); continue; }
    ctx.beginPath(); ctx.arc(X(r.ratio), Y(r.reversal_hz), 5, 0, 2 * Math.PI); ctx.stroke();
  }
  if ($("show-fig6").checked) for (const r of o.figure6_measured) {
    ctx.strokeStyle = "#0a7d27"; ctx.fillStyle = "#0a7d27";
    if (r.reversal_hz === null) { tri(ctx, X(r.ratio), top, "#0a7d27", true); continue; }
    const x = X(r.ratio), y = Y(r.reversal_hz);
    ctx.beginPath();
    if (r.sd_hz) { ctx.moveTo(x, Y(r.reversal_hz - r.sd_hz)); ctx.lineTo(x, Y(r.reversal_hz + r.sd_hz)); }
    if (r.ratio_sd) { ctx.moveTo(X(r.ratio - r.ratio_sd), y); ctx.lineTo(X(r.ratio + r.ratio_sd), y); }
    ctx.stroke();
    ctx.fillRect(x - 4, y - 4, 8, 8);
  }
}

function tri(ctx, x, y, c, filled) {
  ctx.beginPath(); ctx.moveTo(x, y + 2); ctx.lineTo(x - 6, y + 12); ctx.lineTo(x + 6, y + 12); ctx.closePath();
  ctx.strokeStyle = c; ctx.fillStyle = c;
  if (filled) ctx.fill(); else ctx.stroke();
}

function drawMap() {
  const m = state.map, c = $("map"), ctx = c.getContext("2d"), W = c.width, H = c.height;
  ctx.clearRect(0, 0, W, H);
  if (!m) return;
  const nr = m.ratios.length, nf = m.frequencies_hz.length;
  const sorted = m.velocity_um_s.map(Math.abs).sort((a, b) => a - b);
  const scale = sorted[Math.floor(0.99 * (sorted.length - 1))] || 1;
  const img = new ImageData(nr, nf);
  for (let i = 0; i < nr; i++) for (let j = 0; j < nf; j++) {
    const [r, g, b] = colour(m.velocity_um_s[i * nf + j] / scale);
    const k = 4 * ((nf - 1 - j) * nr + i);
    img.data[k] = r; img.data[k + 1] = g; img.data[k + 2] = b; img.data[k + 3] = 255;
  }
  const off = document.createElement("canvas");
  off.width = nr; off.height = nf;
  off.getContext("2d").putImageData(img, 0, 0);
  const xr = [m.ratios[0], m.ratios[nr - 1]], yr = [m.frequencies_hz[0], m.frequencies_hz[nf - 1]];
  if (xr[0] === xr[1]) { xr[0] -= 0.5; xr[1] += 0.5; }
  if (yr[0] === yr[1]) { yr[0] -= 0.5; yr[1] += 0.5; }
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(off, PAD.l, PAD.t, W - PAD.l - PAD.r, H - PAD.t - PAD.b);
  const { X, Y } = frame(ctx, W, H, xr, yr, "length ratio l_long / l_short", "frequency (Hz)");
  ctx.save(); ctx.beginPath(); ctx.rect(PAD.l, PAD.t, W - PAD.l - PAD.r, H - PAD.t - PAD.b); ctx.clip();
  drawCurve(ctx, m, X, Y, "#000");
  drawOverlays(ctx, X, Y, PAD.t);
  drawDesign(ctx, X, Y);
  if (state.point) { ctx.strokeStyle = "#ff8c00"; ctx.lineWidth = 2; ctx.strokeRect(X(state.point.ratio) - 5, Y(state.point.frequency_hz) - 5, 10, 10); }
  ctx.restore();
  colourBar(ctx, W, H, scale);
  state.mapAxes = { X, Y, xr, yr, W, H };
}

function drawDesign(ctx, X, Y) {
  const d = state.design;
  if (!d) return;
  ctx.setLineDash([6, 4]); ctx.strokeStyle = "#6a1b9a"; ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(X(state.map.ratios[0]), Y(d.target_hz)); ctx.lineTo(X(state.map.ratios.at(-1)), Y(d.target_hz)); ctx.stroke();
  ctx.setLineDash([]);
  for (const g of d.designs) { ctx.fillStyle = "#6a1b9a"; ctx.beginPath(); ctx.arc(X(g.ratio), Y(g.reversal_hz), 6, 0, 2 * Math.PI); ctx.fill(); }
}

function colourBar(ctx, W, H, scale) {
  const x = W - PAD.r + 16, h = H - PAD.t - PAD.b;
  for (let k = 0; k < h; k++) { const [r, g, b] = colour(1 - 2 * k / h); ctx.fillStyle = `rgb(${r},${g},${b})`; ctx.fillRect(x, PAD.t + k, 14, 1); }
  ctx.strokeStyle = "#444"; ctx.strokeRect(x, PAD.t, 14, h);
  ctx.fillStyle = "#222"; ctx.textAlign = "left"; ctx.textBaseline = "middle";
  for (const v of niceTicks(-scale, scale, 4)) ctx.fillText(String(v), x + 18, PAD.t + h * (1 - v / scale) / 2);
}

function drawReversal() {
  const m = state.map, c = $("reversal"), ctx = c.getContext("2d"), W = c.width, H = c.height;
  ctx.clearRect(0, 0, W, H);
  if (!m) return;
  const roots = m.reversals.flatMap((r) => r.reversal_hz);
  const meas = state.start.overlays.figure6_measured.filter((r) => r.reversal_hz !== null).map((r) => r.reversal_hz + (r.sd_hz || 0));
  const top = Math.max(1, ...roots, ...meas) * 1.08;
  const xr = [m.ratios[0], m.ratios.at(-1)];
  if (xr[0] === xr[1]) { xr[0] -= 0.5; xr[1] += 0.5; }
  const { X, Y } = frame(ctx, W, H, xr, [0, top], "length ratio l_long / l_short", "reversal (Hz)");
  ctx.save(); ctx.beginPath(); ctx.rect(PAD.l, PAD.t, W - PAD.l - PAD.r, H - PAD.t - PAD.b); ctx.clip();
  drawCurve(ctx, m, X, Y, "#0b5cad");
  drawOverlays(ctx, X, Y, PAD.t);
  ctx.restore();
}

function reversalTable() {
  const body = $("reversal-table").querySelector("tbody");
  body.textContent = "";
  for (const r of state.map.reversals) {
    const tr = document.createElement("tr");
    const cell = r.balanced ? "none (identical tails: no net thrust at any frequency)"
      : r.reversal_hz.length ? r.reversal_hz.map((x) => x.toFixed(6)).join(", ") : "none in range";
    for (const t of [String(r.ratio), cell]) { const td = document.createElement("td"); td.textContent = t; tr.append(td); }
    body.append(tr);
  }
}

// ---- calls --------------------------------------------------------------
let pending = 0;
function changed() {
  state.inputAt = performance.now();
  // One request per animation frame at most; the server cancels the one it supersedes.
  if (pending) return;
  pending = requestAnimationFrame(() => { pending = 0; requestMap(); });
}

async function requestMap() {
  const inputAt = state.inputAt, sent = performance.now();
  try {
    const m = await answer(await post("/api/map", { view: view() }, "map"));
    clearErrors();
    state.map = m;
    drawMap(); drawReversal(); reversalTable();
    const drawn = performance.now();
    window.twotail.draws.push({ inputAt, drawnAt: drawn, ms: drawn - inputAt, points: m.velocity_um_s.length });
    $("map-time").textContent = `${m.velocity_um_s.length.toLocaleString("en")} points, ${Math.round(drawn - sent)} ms`;
    $("status").textContent = "ready";
    reproduce();
    if (state.point) openPoint(state.point.ratio, state.point.frequency_hz);
  } catch (e) {
    if (e.name !== "AbortError") { clearErrors(); showError(e, "robot"); $("status").textContent = "the view has an error"; }
  }
}

async function reproduce() {
  try {
    const r = await answer(await post("/api/reproduce", { view: view() }, "reproduce"));
    $("command").textContent = r.command;
    $("command-set").hidden = !r.command_with_set;
    $("command-set").textContent = r.command_with_set ? "or, without the file:\n" + r.command_with_set : "";
    $("python").textContent = "import twotail\n" + r.python;
  } catch (e) { showError(e, "robot"); }
}

function nearest(values, v) {
  let best = 0;
  values.forEach((x, i) => { if (Math.abs(x - v) < Math.abs(values[best] - v)) best = i; });
  return values[best];
}

async function openPoint(ratio, frequency) {
  state.point = { ratio, frequency_hz: frequency };
  $("td-run").disabled = false;
  try {
    const p = await answer(await post("/api/point", { view: view(), ratio, frequency_hz: frequency }, "point"));
    const rows = [["ratio", p.ratio], ["frequency (Hz)", p.frequency_hz], ["velocity (µm/s)", p.velocity_um_s.toPrecision(5)],
      ["head angle amplitude (rad)", p.head_angle_amplitude_rad.toPrecision(4)],
      ["sperm number, short / long", `${p.sperm_number_short.toPrecision(4)} / ${p.sperm_number_long.toPrecision(4)}`],
      ["thrust short / long (nN)", `${(p.thrust_short_n * 1e9).toPrecision(4)} / ${(p.thrust_long_n * 1e9).toPrecision(4)}`],
      ["thrust head (nN)", (p.thrust_head_n * 1e9).toPrecision(4)]];
    table($("point-out"), rows);
    $("point-out").classList.remove("muted");
    showSvg($("strobe"), p.strobe_svg);
    document.querySelector('.error[data-for="point"]').textContent = "";
    drawMap();
  } catch (e) { showError(e, "point"); }
}

function table(el, rows) {
  el.textContent = "";
  const t = document.createElement("table");
  for (const [k, v] of rows) { const tr = t.insertRow(); tr.insertCell().textContent = k; tr.insertCell().textContent = String(v); }
  el.append(t);
}

function showSvg(img, svg) {
  if (img.dataset.url) URL.revokeObjectURL(img.dataset.url);
  const url = URL.createObjectURL(new Blob([svg], { type: "image/svg+xml" }));
  img.dataset.url = url; img.src = url; img.hidden = false;
}

async function runTimeDomain() {
  const p = state.point;
  if (!p) return;
  $("td-out").textContent = ""; $("td-strobe").hidden = true;
  try {
    const { job } = await answer(await post("/api/time-domain", { view: view(), ratio: p.ratio, frequency_hz: p.frequency_hz }));
    state.job = job;
    $("td-cancel").hidden = false; $("td-progress").hidden = false; $("td-progress").value = 0;
    pollJob(job, false);
  } catch (e) { showError(e, "point"); }
}

async function pollJob(job, cancel) {
  if (state.job !== job) return;
  try {
    const r = await answer(await post("/api/job", { job, cancel }));
    if (r.running) {
      if (r.total) { $("td-progress").max = r.total; $("td-progress").value = r.done; }
      $("td-out").textContent = `time-domain model: ${r.done} of at most ${r.total} periods`;
      setTimeout(() => pollJob(job, false), 250);
      return;
    }
    endJob();
    table($("td-out"), [["time-domain velocity (µm/s)", r.velocity_um_s.toPrecision(5)],
      ["head angle amplitude (rad)", r.head_angle_amplitude_rad.toPrecision(4)], ["periods", r.periods]]);
    showSvg($("td-strobe"), r.strobe_svg);
  } catch (e) {
    endJob();
    $("td-out").textContent = e.status === 409 ? "time-domain run cancelled" : "";
    if (e.status !== 409) showError(e, "point");
  }
}

function endJob() { state.job = null; $("td-cancel").hidden = true; $("td-progress").hidden = true; }

async function design() {
  const target = Number($("target").value);
  clearErrors(["target_hz"]);
  try {
    const d = await answer(await post("/api/design", { view: view(), target_hz: target }, "design"));
    state.design = d;
    const out = $("design-out");
    out.textContent = d.designs.length
      ? d.designs.map((g) => `ratio ${g.ratio.toFixed(4)}: long tail ${g.long_length_um.toFixed(1)} µm, reversal ${g.reversal_hz.toFixed(4)} Hz`).join("\n")
      : `no ratio up to ${state.map ? state.map.ratios.at(-1) : "the grid's largest"} reverses at ${target} Hz`;
    if (d.notes.length) out.textContent += "\n" + d.notes.join("\n");
    drawMap();
  } catch (e) { showError(e, "target_hz"); }
}

async function exportFile(what) {
  try {
    const r = await post("/api/export", { view: view(), what });
    if (!r.ok) await answer(r);
    const blob = await r.blob();
    const name = (r.headers.get("Content-Disposition") || "").match(/filename="([^"]+)"/);
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob); a.download = name ? name[1] : what;
    document.body.append(a); a.click(); a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  } catch (e) { showError(e, "robot"); }
}

// ---- wiring ---------------------------------------------------------------
function wire() {
  $("shipped").addEventListener("change", () => {
    const r = state.start.robots.find((x) => x.name === $("shipped").value);
    if (r) loadRobot(r.robot);
  });
  $("beam").addEventListener("change", () => { state.beam = $("beam").value; changed(); });
  for (const id of ["ratio", "freq"]) $(id).addEventListener("input", changed);
  for (const id of ["show-fig2a", "show-fig6"]) $(id).addEventListener("change", () => { drawMap(); drawReversal(); });
  $("load").addEventListener("change", async () => {
    const f = $("load").files[0];
    if (!f) return;
    try { loadRobot(JSON.parse(await f.text())); $("shipped").value = ""; }
    catch (e) { showError({ message: `${f.name}: not a JSON robot file (${e.message})`, setting: "robot" }, "robot"); }
  });
  $("download-robot").addEventListener("click", () => exportFile("robot"));
  document.querySelectorAll("[data-export]").forEach((b) => b.addEventListener("click", () => exportFile(b.dataset.export)));
  $("design").addEventListener("click", design);
  $("target").addEventListener("keydown", (e) => { if (e.key === "Enter") design(); });
  $("td-run").addEventListener("click", runTimeDomain);
  $("td-cancel").addEventListener("click", () => { if (state.job) pollJob(state.job, true); });
  $("map").addEventListener("click", (e) => {
    const a = state.mapAxes, m = state.map;
    if (!a || !m) return;
    const rect = $("map").getBoundingClientRect();
    const px = (e.clientX - rect.left) * a.W / rect.width, py = (e.clientY - rect.top) * a.H / rect.height;
    const ratio = a.xr[0] + (px - PAD.l) / (a.W - PAD.l - PAD.r) * (a.xr[1] - a.xr[0]);
    const f = a.yr[0] + (a.H - PAD.b - py) / (a.H - PAD.t - PAD.b) * (a.yr[1] - a.yr[0]);
    if (ratio < a.xr[0] || ratio > a.xr[1] || f < a.yr[0] || f > a.yr[1]) return;
    openPoint(nearest(m.ratios, ratio), nearest(m.frequencies_hz, f));
  });
}

async function main() {
  const r = await fetch("/api/start");
  state.start = await r.json();
  for (const b of state.start.robots) $("shipped").add(new Option(b.name, b.name));
  for (const b of state.start.beams) $("beam").add(new Option(b, b));
  $("ratio").value = state.start.ratio; $("freq").value = state.start.freq;
  buildSettings();
  wire();
  $("shipped").value = "figure2a";
  loadRobot(state.start.robots.find((x) => x.name === "figure2a").robot);
}

main().catch((e) => { $("status").textContent = "could not start: " + e.message; });
