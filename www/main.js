// The page: drives the frame loop, turns clicks and keys into calls on the
// WebAssembly App, and shows what it says. All estimation and drawing of the
// charts happens in Rust; the scene is drawn by scene.js.
import init, { App, drawMonteCarlo, parseWrenchCsv } from '../pkg/contact_ekf.js';
import { blend, drawScene } from './scene.js';

const $ = (id) => document.getElementById(id);
const DEG = Math.PI / 180;
const KEYS = ['force', 'alpha_deg', 'beta_deg', 'gamma_deg', 'y', 'z'];
const SYMBOLS = ['F', 'α', 'β', 'γ', 'y', 'z'];
const UNIT = { force: 'N', alpha_deg: '°', beta_deg: '°', gamma_deg: '°', y: 'mm', z: 'mm' };
const VIEWS = ['raw', 'correlation', 'relative'];
const MOVE_NAMES = { turn: 'Turning the peg 180°…', tilt: 'Tilting the end effector…', reverse: 'Reversing the sliding direction…' };
const COMBINED = 'Making a combined move…';

const minus = (text) => text.replace(/-/g, '−');
/** A value in the unit it is shown in: N, degrees, mm. */
function shown(key, v) {
  if (key === 'force') return minus(v.toFixed(3));
  if (key === 'y' || key === 'z') return minus((v * 1000).toFixed(2));
  return minus(v.toFixed(2));
}

let app;
let snap;
let shownContacts = -1;
const view = { heat: 'raw', ghost: true };
const player = { playing: true, speed: 200, carry: 0, auto: false, waitUntil: 0, anim: null, last: 0 };
const dirty = { scene: true, traces: true, heat: true };
const frameTimes = [];
// Read by `make bench`: the time each drawn frame took, in milliseconds.
window.contactEkf = { frameTimes };

const canvases = { scene: $('scene'), traces: $('traces'), heatmap: $('heatmap') };

function showError(message) {
  $('status-error').textContent = message;
}

/** Run a call on the app; an error is shown and the app stays as it was.
 *  The message stays until the next action clears it. */
function attempt(f) {
  try {
    return { ok: true, result: f() };
  } catch (err) {
    showError(err && err.message ? err.message : String(err));
    return { ok: false };
  }
}

function pose(values) {
  return {
    alpha: values.alpha_deg * DEG,
    beta: values.beta_deg * DEG,
    gamma: values.gamma_deg * DEG,
    y: values.y,
    z: values.z,
    F: values.force,
    r: snap.r,
    l: snap.l,
  };
}
const truthPose = () => pose(snap.truth ?? snap.estimate);
const ghostPose = () => pose(snap.estimate);

// ------------------------------------------------------------------ status

function listNames(indices) {
  return indices.map((i) => SYMBOLS[i]).join(', ');
}

function dependencyText(deps) {
  return deps
    .map((d) => `${SYMBOLS[KEYS.indexOf(d.a)]}–${SYMBOLS[KEYS.indexOf(d.b)]} (ρ ${minus(d.rho.toFixed(2))})`)
    .join(', ');
}

/** What the filter knows, in plain words: the determined states, and the
 *  combinations its dependencies pin down (a sum where ρ < 0, a
 *  difference where ρ > 0). */
function knowledge(s) {
  const name = (k) => SYMBOLS[KEYS.indexOf(k)];
  const linked = (a, b) => s.dependencies.find((d) => (d.a === a && d.b === b) || (d.a === b && d.b === a));
  const parts = [];
  const known = KEYS.filter((k) => s.determined[k]);
  if (known.length) parts.push(known.map(name).join(', '));
  const angles = ['alpha_deg', 'beta_deg', 'gamma_deg'].filter((k) => !s.determined[k]);
  if (angles.length === 3 && linked(angles[0], angles[1]) && linked(angles[0], angles[2]) && linked(angles[1], angles[2])) {
    parts.push('only the sum α + β + γ');
  } else if (angles.length === 2 && linked(angles[0], angles[1])) {
    const sign = linked(angles[0], angles[1]).rho < 0 ? '+' : '−';
    parts.push(`only ${name(angles[0])} ${sign} ${name(angles[1])}`);
  }
  if (!s.determined.y && !s.determined.z && linked('y', 'z')) parts.push('one combination of y and z (the moment arm)');
  return parts.length ? parts.join('; ') : 'nothing yet';
}

function statusLines(s) {
  const what = s.change ?? 'first contact';
  if (s.filtering) {
    return [`Contact ${s.contact}: ${minus(what)} — filtering sample ${s.sample} of ${s.samples}`, minus(s.reason)];
  }
  const open = KEYS.map((k, i) => (s.determined[k] ? -1 : i)).filter((i) => i >= 0);
  if (s.identified && !s.can_advance) {
    return [
      `Identified: all six uncertainties determined after ${s.identified_at} contact${s.identified_at === 1 ? '' : 's'}`,
      `${s.contacts_done} contacts made (${s.mode}). The log below shows P after each one.`,
    ];
  }
  if (s.identified) {
    return [`All six determined after contact ${s.contact}`, 'The paper’s sequence continues with its next move.'];
  }
  const main = `Contact ${s.contact} done. Known: ${knowledge(s)}`;
  let detail;
  if (!s.can_advance && s.contacts_done >= s.max_contacts) {
    detail = `The contact limit (${s.max_contacts}) is reached. Reset or pick another scenario.`;
  } else if (s.scripted && s.can_advance) {
    detail = 'The next move of the sequence follows.';
  } else if (s.scripted) {
    detail = 'The sequence is done. Choose a move by hand, or Reset.';
  } else {
    detail = `Still open: ${listNames(open)}. Press Next contact (it picks a marked move at random), or pick one yourself.`;
  }
  return [main, detail];
}

function updateStates(s) {
  const dependents = new Map();
  for (const d of s.dependencies) {
    for (const [a, b] of [[d.a, d.b], [d.b, d.a]]) {
      if (!dependents.has(a)) dependents.set(a, []);
      dependents.get(a).push(SYMBOLS[KEYS.indexOf(b)]);
    }
  }
  const rows = KEYS.map((k, i) => {
    const status = s.determined[k] ? 'determined' : dependents.has(k) ? 'dependent' : 'undetermined';
    const label = status === 'dependent' ? `linked to ${dependents.get(k).join(', ')}` : status === 'determined' ? 'determined' : 'open';
    return `<tr data-status="${status}"><td class="sym">${SYMBOLS[i]}</td>` +
      `<td>${shown(k, s.estimate[k])} ± ${shown(k, s.std[k]).replace('−', '')} ${UNIT[k]}</td>` +
      `<td class="status">${label}</td></tr>`;
  });
  $('states').tBodies[0].innerHTML = rows.join('');
  $('candidates').textContent = s.candidates.length
    ? `Marked (●): ${minus(s.candidates.join(', '))}; + nats = predicted gain`
    : 'Every state is determined.';
  const c = s.consistency;
  $('consistency').textContent = c ? consistencyText(c) : '';
  $('consistency').title = c ? [c.nees ? checkText('NEES', c.nees) : null, checkText('NIS', c.nis)].filter(Boolean).join(', ') : '';
  $('consistency').dataset.consistent = String(c ? c.consistent : true);
}

function updateControls(s) {
  const room = s.contacts_done + (s.filtering ? 1 : 0) < s.max_contacts;
  const gain = new Map(s.gains.map((g) => [g.moves, g.nats]));
  const shownGain = (moves) => (gain.has(moves) ? `+${gain.get(moves).toFixed(1)}` : '');
  $('next').disabled = !(s.filtering || s.can_advance);
  for (const [id, key] of [['move-turn', 'turn'], ['move-tilt', 'tilt'], ['move-reverse', 'reverse']]) {
    const b = $(id);
    b.dataset.excites = String(s.excites[key]);
    b.disabled = !room || (key === 'tilt' && s.tilt_now === null);
    b.querySelector('.gain').textContent = shownGain(key);
    const predicted = gain.has(key) ? `; predicted information gain ${gain.get(key).toFixed(1)} nats` : '';
    b.setAttribute('aria-description', (s.excites[key] ? 'excites an undetermined state' : 'excites nothing undetermined') + predicted);
  }
  for (const option of $('combined').options) {
    const base = option.textContent.replace(/\s*\(.*\)$/, '');
    option.textContent = gain.has(option.value) ? `${base} (${shownGain(option.value)})` : base;
  }
  $('move-combined').disabled = !room || s.tilt_now === null;
  $('move-tilt').title = s.tilt_now === null ? 'No tilt keeps α in band' : `Rotate the end effector by ${minus((s.tilt_now >= 0 ? '+' : '') + s.tilt_now)}°: excites α — key A`;
  $('step').disabled = !s.filtering;
  $('play').textContent = player.playing ? 'Pause' : 'Play';
}

function checkText(name, c) {
  return `${name} ${c.value.toFixed(2)} ${c.within ? '∈' : '∉'} [${c.low.toFixed(2)}, ${c.high.toFixed(2)}]`;
}

/** The short verdict the states panel shows; the log has the bounds. */
function consistencyText(c) {
  const mark = (name, k, digits) => `${name} ${k.value.toFixed(digits)} ${k.within ? '✓' : '✗'}`;
  const parts = [c.nees ? mark('NEES', c.nees, 1) : null, mark('NIS', c.nis, 2)].filter(Boolean).join(' · ');
  return c.consistent ? `${parts} (95% bounds)` : `${parts}: the model does not fit`;
}

function updateStatus() {
  const [main, detail] = statusLines(snap);
  $('status-main').textContent = main;
  $('status-detail').textContent = detail;
  $('status').dataset.identified = String(snap.identified);
}

function cell(text) {
  return `<td>${text}</td>`;
}

function updateLog() {
  const { contacts, paper_final } = app.log();
  shownContacts = contacts.length;
  $('log').innerHTML = contacts.map((c, n) => {
    const r = c.result;
    const head = `<tr><th></th>${KEYS.map((k, i) => `<th>${SYMBOLS[i]} (${UNIT[k]})</th>`).join('')}</tr>`;
    const row = (name, values, f = shown) => `<tr><td>${name}</td>${KEYS.map((k) => cell(values ? f(k, values[k]) : '—')).join('')}</tr>`;
    const rows = [
      row('estimate', r.estimate),
      row('σ', r.std),
      r.truth ? row('truth', r.truth) : '',
      row('status', r.determined, (k, d) => (d ? 'determined' : 'open')),
      paper_final && n === contacts.length - 1 ? row('paper’s final', paper_final) : '',
    ].join('');
    const factor = c.p_factor ? `  ${c.p_factor}` : '';
    const p = `P${factor}\n` + SYMBOLS.map((s) => s.padStart(9)).join('') + '\n' +
      c.p_rows.map((rowValues) => rowValues.map((v) => minus(v).padStart(9)).join('')).join('\n');
    const deps = r.dependencies.length ? `Dependencies: ${dependencyText(r.dependencies)}. ` : '';
    const checks = [r.nees ? checkText('NEES', r.nees) : null, checkText('NIS', r.nis)].filter(Boolean).join(', ');
    const next = c.candidates.length ? `Moves that would help next: ${minus(c.candidates.join(', '))}.` : 'Everything determined.';
    return `<li><h3>Contact ${r.index} — ${c.label}</h3><p class="reason">${r.reason}</p>` +
      `<table>${head}${rows}</table><pre aria-label="P after contact ${r.index}">${p}</pre><p>${deps}${next}</p>` +
      `<p class="checks">Consistency (95% bounds): ${checks}.</p></li>`;
  }).join('');
}

/** Read the app's state and mark what needs redrawing. */
function refresh() {
  snap = app.state();
  if (snap.contacts_done !== shownContacts) updateLog();
  updateStatus();
  updateStates(snap);
  updateControls(snap);
  dirty.scene = dirty.traces = dirty.heat = true;
}

// ---------------------------------------------------------------- settings

function fillSettings() {
  const values = app.settings();
  for (const el of $('settings').elements) {
    if (!el.name) continue;
    const value = values[el.name];
    el.value = value === null ? '' : String(value);
    el.disabled = value === null; // recorded data has no simulated noise or sample count
    el.removeAttribute('aria-invalid');
    el.parentElement.querySelector('.error').textContent = '';
  }
}

function settingChanged(event) {
  const el = event.target;
  if (!el.name) return;
  const error = el.parentElement.querySelector('.error');
  try {
    app.set_setting(el.name, el.value);
    error.textContent = '';
    el.removeAttribute('aria-invalid');
    startScenario();
  } catch (err) {
    error.textContent = err.message;
    el.setAttribute('aria-invalid', 'true');
  }
}
// Inputs of the settings form that sit elsewhere on the page (form="settings").
for (const el of $('settings').elements) {
  if (el.form === $('settings') && !$('settings').contains(el)) el.addEventListener('change', settingChanged);
}
$('settings').addEventListener('change', settingChanged);
$('settings').addEventListener('submit', (event) => event.preventDefault());

// ------------------------------------------------------------------ player

function animationMs() {
  return Math.max(150, Math.min(900, 900 * 200 / player.speed));
}

/** Make the next contact: the strategy's choice, or a move by hand. */
function makeContact(kind) {
  const from = { truth: truthPose(), ghost: ghostPose() };
  const outcome = attempt(() => {
    if (snap.filtering) app.finish_contact();
    if (kind === 'next') return app.next_contact();
    app.apply_move(kind);
    return true;
  });
  refresh();
  if (!outcome.ok || !outcome.result) return;
  const moved = snap.change ?? '';
  const label = moved.includes(' + ')
    ? COMBINED
    : Object.entries(MOVE_NAMES).find(([k]) => moved.toLowerCase().startsWith(k))?.[1] ?? `${moved}…`;
  player.anim = { from, start: performance.now(), duration: animationMs(), label };
  player.carry = 0;
  player.waitUntil = 0;
}

/** After a new scenario: a scripted one plays through by itself. */
function startScenario() {
  player.playing = true;
  player.anim = null;
  player.carry = 0;
  player.waitUntil = 0;
  shownContacts = -1;
  fillSettings();
  refresh();
  player.auto = snap.scripted;
}

function setSpeed(v) {
  player.speed = Math.round(10 * Math.pow(500, v / 100));
  $('speed-value').textContent = `${player.speed}/s`;
  $('speed').setAttribute('aria-valuetext', `${player.speed} samples per second`);
}

function frame(now) {
  const t0 = performance.now();
  const dt = player.last ? Math.min(0.1, (now - player.last) / 1000) : 0;
  player.last = now;
  if (player.anim) {
    dirty.scene = true;
  } else if (player.playing && snap.filtering) {
    player.carry += player.speed * dt;
    const n = Math.floor(player.carry);
    if (n > 0) {
      player.carry -= n;
      attempt(() => app.step(n));
      refresh();
    }
  } else if (player.playing && player.auto && snap.can_advance) {
    if (!player.waitUntil) player.waitUntil = now + animationMs();
    else if (now >= player.waitUntil) makeContact('next');
  }
  const drew = draw(now);
  if (drew) {
    frameTimes.push(performance.now() - t0);
    if (frameTimes.length > 2000) frameTimes.splice(0, 1000);
  }
  requestAnimationFrame(frame);
}

function draw(now) {
  const dpr = window.devicePixelRatio || 1;
  let drew = false;
  if (dirty.scene) {
    let truth = truthPose();
    let ghost = ghostPose();
    let caption = `Contact ${snap.contact}${snap.turn_sign < 0 ? ' · peg turned 180°' : ''}`;
    if (player.anim) {
      const t = Math.min(1, (now - player.anim.start) / player.anim.duration);
      const eased = t < 0.5 ? 2 * t * t : 1 - Math.pow(-2 * t + 2, 2) / 2;
      truth = blend(player.anim.from.truth, truth, eased);
      ghost = blend(player.anim.from.ghost, ghost, eased);
      caption = player.anim.label;
      if (t >= 1) player.anim = null;
    } else if (!snap.truth) {
      caption += ' · recorded data: the pose shown is the estimate';
    }
    if ($('scene-caption').textContent !== caption) $('scene-caption').textContent = caption;
    drawScene(canvases.scene.getContext('2d'), dpr, truth, view.ghost && snap.truth ? ghost : null);
    dirty.scene = Boolean(player.anim);
    drew = true;
  }
  if (dirty.traces) {
    attempt(() => app.draw_traces(canvases.traces, dpr));
    dirty.traces = false;
    drew = true;
  }
  if (dirty.heat) {
    attempt(() => app.draw_heatmap(canvases.heatmap, view.heat, dpr));
    dirty.heat = false;
    drew = true;
  }
  return drew;
}

function fitCanvases() {
  const dpr = window.devicePixelRatio || 1;
  for (const c of Object.values(canvases)) {
    const box = c.parentElement.getBoundingClientRect();
    const w = Math.max(1, Math.round(box.width * dpr));
    const h = Math.max(1, Math.round(box.height * dpr));
    if (c.width !== w || c.height !== h) {
      c.width = w;
      c.height = h;
    }
  }
  dirty.scene = dirty.traces = dirty.heat = true;
}

// ---------------------------------------------------------------- controls

function setView(name) {
  view.heat = name;
  for (const b of document.querySelectorAll('.views button')) b.setAttribute('aria-pressed', String(b.dataset.view === name));
  dirty.heat = true;
}

function togglePlay() {
  player.playing = !player.playing;
  player.waitUntil = 0;
  updateControls(snap);
}

function step() {
  if (!snap.filtering) return;
  player.playing = false;
  attempt(() => app.step(1));
  refresh();
}

function loadPreset(name) {
  if (attempt(() => app.load_preset(name)).ok) startScenario();
}

const actions = {
  next: () => makeContact('next'),
  turn: () => makeContact('turn'),
  tilt: () => makeContact('tilt'),
  reverse: () => makeContact('reverse'),
  combined: () => makeContact($('combined').value),
  play: togglePlay,
  step,
  seq1: () => loadPreset('paper-seq1'),
  seq2: () => loadPreset('paper-seq2'),
  experiment: () => loadPreset('experiment'),
  randomise: () => attempt(() => app.randomise_truth()).ok && startScenario(),
  reset: () => attempt(() => app.reset()).ok && startScenario(),
  help: () => ($('help').open ? $('help').close() : $('help').showModal()),
  view: () => setView(VIEWS[(VIEWS.indexOf(view.heat) + 1) % VIEWS.length]),
  ghost: () => {
    $('ghost').checked = !$('ghost').checked;
    view.ghost = $('ghost').checked;
    dirty.scene = true;
  },
  faster: () => { $('speed').value = String(Math.min(100, Number($('speed').value) + 10)); setSpeed(Number($('speed').value)); },
  slower: () => { $('speed').value = String(Math.max(0, Number($('speed').value) - 10)); setSpeed(Number($('speed').value)); },
};

const buttons = {
  next: 'next', 'move-turn': 'turn', 'move-tilt': 'tilt', 'move-reverse': 'reverse', 'move-combined': 'combined', play: 'play', step: 'step',
  'preset-seq1': 'seq1', 'preset-seq2': 'seq2', 'preset-experiment': 'experiment', randomise: 'randomise',
  reset: 'reset', 'help-open': 'help',
};
/** A person's action: the last action's error goes. */
function act(action) {
  showError('');
  actions[action]();
}
for (const [id, action] of Object.entries(buttons)) $(id).addEventListener('click', () => act(action));
for (const b of document.querySelectorAll('.views button')) b.addEventListener('click', () => setView(b.dataset.view));
$('ghost').addEventListener('change', () => { view.ghost = $('ghost').checked; dirty.scene = true; });
$('speed').addEventListener('input', () => setSpeed(Number($('speed').value)));

const keys = {
  n: 'next', t: 'turn', a: 'tilt', r: 'reverse', c: 'combined', ' ': 'play', s: 'step', 1: 'seq1', 2: 'seq2', e: 'experiment',
  x: 'randomise', 0: 'reset', '?': 'help', v: 'view', g: 'ghost', '+': 'faster', '=': 'faster', '-': 'slower',
};
document.addEventListener('keydown', (event) => {
  if (event.ctrlKey || event.metaKey || event.altKey) return;
  const tag = event.target.tagName;
  if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA') return;
  if ($('help').open && event.key !== '?') return;
  const action = keys[event.key.toLowerCase()];
  if (!action) return;
  if (event.key === ' ' && tag === 'BUTTON') return; // Space on a focused button presses it
  event.preventDefault();
  act(action);
});

// ------------------------------------------------------------- Monte Carlo

const mc = { worker: null, csv: '', result: null, done: 0, total: 0 };
const WORKER_URL = new URL('./montecarlo.js', import.meta.url);

function mcButtons(running) {
  $('mc-run').disabled = running;
  $('mc-cancel').disabled = !running;
  $('mc-export').disabled = running || !mc.csv;
}

function mcTable(result) {
  $('mc-table').tBodies[0].innerHTML = result.strategies.map((s) => {
    const worst = Math.max(...Object.values(s.error_sigma));
    const nees = `${s.nees.value.toFixed(2)} (${s.nees.low.toFixed(2)}–${s.nees.high.toFixed(2)}) ${s.nees.within ? '✓' : '✗'}`;
    return `<tr><td>${s.strategy}</td><td>${s.mean_contacts === null ? '—' : s.mean_contacts.toFixed(2)}</td>` +
      `<td>${s.median_contacts}</td><td>${s.max_contacts_needed}</td><td>${(100 * s.not_identified).toFixed(2)}%</td>` +
      `<td class="${s.nees.within ? '' : 'bad'}">${nees}</td><td>≤ ${worst.toFixed(2)}</td></tr>`;
  }).join('');
}

function drawHistogram() {
  if (!mc.result) return;
  const c = $('mc-histogram');
  const dpr = window.devicePixelRatio || 1;
  const box = c.parentElement.getBoundingClientRect();
  c.width = Math.max(1, Math.round(box.width * dpr));
  c.height = Math.max(1, Math.round(box.height * dpr));
  attempt(() => drawMonteCarlo(c, mc.result, dpr));
}

function runMonteCarlo() {
  const strategies = [...document.querySelectorAll('.mc-strategies input:checked')].map((i) => i.value);
  const text = $('mc-runs').value.trim();
  const runs = /^\d+$/.test(text) ? Number(text) : text;
  const config = { ...app.scenario_config(), runs, strategies };
  mc.worker?.terminate();
  mc.worker = new Worker(WORKER_URL, { type: 'module' });
  mc.csv = '';
  mcButtons(true);
  $('mc-progress').value = 0;
  $('mc-status').textContent = 'Starting…';
  mc.worker.onmessage = ({ data }) => {
    if (data.type === 'progress') {
      mc.done = data.done;
      mc.total = data.total;
      $('mc-progress').max = data.total;
      $('mc-progress').value = data.done;
      $('mc-status').textContent = `${data.done.toLocaleString('en')} of ${data.total.toLocaleString('en')} runs`;
    } else if (data.type === 'done') {
      mc.result = data.result;
      mc.csv = data.csv;
      mc.worker.terminate();
      mc.worker = null;
      $('mc-status').textContent = `Done: ${mc.total.toLocaleString('en')} runs.`;
      mcTable(data.result);
      drawHistogram();
      mcButtons(false);
    } else {
      mc.worker.terminate();
      mc.worker = null;
      $('mc-status').textContent = data.message;
      mcButtons(false);
    }
  };
  mc.worker.onerror = (event) => {
    $('mc-status').textContent = `The Monte Carlo worker failed: ${event.message}`;
    mc.worker = null;
    mcButtons(false);
  };
  mc.worker.postMessage({ config, wasm: wasmModule() });
}

function cancelMonteCarlo() {
  mc.worker?.terminate();
  mc.worker = null;
  $('mc-status').textContent = `Cancelled after ${mc.done.toLocaleString('en')} of ${mc.total.toLocaleString('en')} runs.`;
  mcButtons(false);
}

function exportCsv() {
  const url = URL.createObjectURL(new Blob([mc.csv], { type: 'text/csv' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = 'contact-ekf-monte-carlo.csv';
  a.click();
  URL.revokeObjectURL(url);
}

$('mc-run').addEventListener('click', runMonteCarlo);
$('mc-cancel').addEventListener('click', cancelMonteCarlo);
$('mc-export').addEventListener('click', exportCsv);
new ResizeObserver(drawHistogram).observe($('mc-histogram').parentElement);

// ------------------------------------------------------- data and exports

const MAX_FILE_BYTES = 50 * 1024 * 1024;
const imported = { contacts: [] }; // { rows, file }

function download(name, text, type) {
  const url = URL.createObjectURL(text instanceof Blob ? text : new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

function moveSelect(index) {
  const options = [['turn', 'Turn 180°'], ['tilt', 'Tilt by'], ['reverse', 'Reverse sliding'], ['turn+reverse', 'Turn + Reverse'],
    ['tilt+turn', 'Tilt + Turn'], ['tilt+reverse', 'Tilt + Reverse'], ['tilt+turn+reverse', 'Tilt + Turn + Reverse']];
  return `<select data-contact="${index}" aria-label="Move before contact ${index + 1}">` +
    options.map(([v, t]) => `<option value="${v}">${t}</option>`).join('') + '</select> ' +
    `<input data-tilt="${index}" value="26" inputmode="decimal" aria-label="Tilt before contact ${index + 1} (degrees)"> °`;
}

function showImport() {
  const table = $('import-table');
  table.hidden = imported.contacts.length === 0;
  $('import-run').hidden = imported.contacts.length === 0;
  table.tBodies[0].innerHTML = imported.contacts.map((c, i) =>
    `<tr><td>${i + 1}</td><td>${c.rows.length}</td><td>${c.file}</td><td>${i === 0 ? 'first contact' : moveSelect(i)}</td></tr>`).join('');
}

/** Read the chosen files in name order; one bad file refuses them all. */
async function importFiles(files) {
  $('import-error').textContent = '';
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, 'en', { numeric: true }));
  const contacts = [];
  for (const file of sorted) {
    if (file.size > MAX_FILE_BYTES) {
      $('import-error').textContent = `${file.name}: the file is ${(file.size / 1048576).toFixed(1)} MB, more than the 50 MB this tool reads`;
      return;
    }
    try {
      for (const rows of parseWrenchCsv(await file.text())) contacts.push({ rows, file: file.name });
    } catch (err) {
      $('import-error').textContent = `${file.name}: ${err.message}`;
      return;
    }
  }
  imported.contacts = contacts;
  showImport();
}

function runImported() {
  const moves = imported.contacts.slice(1).map((_, k) => {
    const i = k + 1;
    const names = document.querySelector(`select[data-contact="${i}"]`).value.split('+');
    const tilt = Number(document.querySelector(`input[data-tilt="${i}"]`).value);
    const change = names.map((n) => (n === 'tilt' ? { tilt_deg: tilt } : n));
    return change.length === 1 ? change[0] : change;
  });
  const measurements = imported.contacts.map((c) => c.rows);
  try {
    app.load_recorded({ measurements, moves });
    $('import-error').textContent = '';
    startScenario();
  } catch (err) {
    $('import-error').textContent = err.message;
  }
}

$('csv-files').addEventListener('change', (e) => importFiles(e.target.files));
$('drop').addEventListener('dragover', (e) => { e.preventDefault(); $('drop').dataset.over = 'true'; });
$('drop').addEventListener('dragleave', () => { $('drop').dataset.over = 'false'; });
$('drop').addEventListener('drop', (e) => {
  e.preventDefault();
  $('drop').dataset.over = 'false';
  importFiles(e.dataTransfer.files);
});
$('import-run').addEventListener('click', runImported);

$('export-json').addEventListener('click', () => download('contact-ekf-result.json', JSON.stringify(app.result(), null, 2), 'application/json'));
$('export-samples').addEventListener('click', () => download('contact-ekf-samples.csv', app.readings_csv(), 'text/csv'));
$('export-traces').addEventListener('click', () => download('contact-ekf-traces.csv', app.traces_csv(), 'text/csv'));
$('export-p').addEventListener('click', () => download('contact-ekf-covariance.csv', app.covariance_csv(), 'text/csv'));
$('export-png').addEventListener('click', () => {
  // Each canvas redrawn at 1920×1080 with text to match.
  for (const [name, draw] of [
    ['scene', (c, s) => drawScene(c.getContext('2d'), s, truthPose(), view.ghost && snap.truth ? ghostPose() : null)],
    ['traces', (c, s) => app.draw_traces(c, s)],
    ['heatmap', (c, s) => app.draw_heatmap(c, view.heat, s)],
  ]) {
    const c = document.createElement('canvas');
    c.width = 1920;
    c.height = 1080;
    attempt(() => draw(c, name === 'heatmap' ? 2.6 : 2.2));
    c.toBlob((blob) => download(`contact-ekf-${name}.png`, blob));
  }
});

// A link: #run=1&config=<JSON>&moves=<JSON>.
const LINK_VERSION = '1';

function linkFor(state) {
  const params = new URLSearchParams({ run: LINK_VERSION, config: JSON.stringify(state.config), moves: JSON.stringify(state.moves) });
  return `${location.origin}${location.pathname}#${params}`;
}

$('share').addEventListener('click', async () => {
  const state = app.link_state();
  const link = linkFor(state);
  history.replaceState(null, '', link);
  $('share-link').value = link;
  $('share-link').select();
  let copied = false;
  try {
    await navigator.clipboard.writeText(link);
    copied = true;
  } catch { /* the link stays selected for copying by hand */ }
  showError(state.recorded ? 'The link holds the settings and moves, not the recorded data: import the files again to replay it.' : '');
  $('status-detail').textContent = copied ? 'Link copied.' : 'Link ready: copy it from the box.';
});

/** Open the run a link describes; what cannot be read is said and ignored. */
function openLink() {
  if (!location.hash) return;
  const params = new URLSearchParams(location.hash.slice(1));
  const fail = (why) => {
    showError(`The link was ignored (${why}); this is the default run.`);
    history.replaceState(null, '', location.pathname);
  };
  if (params.get('run') !== LINK_VERSION) return fail(params.has('run') ? `it was made by another version: run=${params.get('run')}` : 'it is not a link to a run');
  let config;
  let moves;
  try {
    config = JSON.parse(params.get('config') ?? '');
    moves = JSON.parse(params.get('moves') ?? '[]');
  } catch {
    return fail('its config or moves are not JSON');
  }
  try {
    app.replay(config, moves);
  } catch (err) {
    return fail(err.message);
  }
  startScenario();
  player.auto = false;
}

// ------------------------------------------------------------------- start

/** The single-file page (make dist) compiles the .wasm it carries into
 *  `globalThis.contactEkfWasm`; served pages fetch it beside the script. */
const wasmModule = () => globalThis.contactEkfWasm;

async function start() {
  await init(wasmModule() ? { module_or_path: wasmModule() } : undefined);
  app = new App();
  setSpeed(Number($('speed').value));
  startScenario();
  openLink();
  new ResizeObserver(fitCanvases).observe(document.querySelector('.board'));
  fitCanvases();
  draw(performance.now());
  performance.mark('contact-ekf-ready');
  document.body.dataset.ready = 'true';
  requestAnimationFrame(frame);
}

start().catch((err) => showError(`The app could not start: ${err && err.message ? err.message : err}`));
