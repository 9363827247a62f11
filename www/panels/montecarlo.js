// Monte Carlo: many runs of each strategy and filter, made by Web Workers
// (montecarlo.js) and recorded in run order by the page's own batch, then
// shown as a histogram (drawn by www/histogram.js) and a table.
import { MonteCarlo } from '../../pkg/contact_ekf.js';
import { look, sceneLook } from '../display.js';
import { $, download, el } from '../dom.js';
import { attempt, checkBroken } from '../errors.js';
import { count, fixed } from '../format.js';
import { tipFor } from '../glossary.js';
import { drawHistogram } from '../histogram.js';
import { filterChoices } from './race.js';

/** One worker a core, the page's thread left to the page. */
const DEFAULT_WORKERS = Math.max(1, (navigator.hardwareConcurrency || 2) - 1);
const MAX_WORKERS = 64;

/** One worker: the single-file page (make dist) carries it as a classic
 *  script, its blob: URL in `globalThis.contactEkfWorker`; served pages start
 *  www/montecarlo.js as a module. */
function startWorker() {
  if (globalThis.contactEkfWorker) return new Worker(globalThis.contactEkfWorker);
  return new Worker(new URL('../montecarlo.js', import.meta.url), { type: 'module' });
}

/** The strategies' and filters' boxes, from the catalogue, and the workers' default. */
export function buildMonteCarlo(s) {
  $('mc-strategies').append(...s.names.strategies.map((k) =>
    el('label', {}, el('input', { type: 'checkbox', value: k.name, checked: true }), ` ${k.name}`)));
  $('mc-filters').append(...filterChoices(s).map((f) =>
    el('label', { title: f.description }, el('input', { type: 'checkbox', value: f.name, checked: f.name === 'ekf' }), ` ${f.label}`)));
  $('mc-workers').value = String(DEFAULT_WORKERS);
}

function mcButtons(s, running) {
  $('mc-run').disabled = running;
  $('mc-cancel').disabled = !running;
  $('mc-export').disabled = running || !s.mc.csv;
}

/** The two consistency checks of the table: their names, the glossary's
 *  entry, what a consistent filter averages and what it is measured on. */
const CHECKS = {
  nees: { name: 'ANEES', term: 'anees', expected: 6, digits: 2, what: 'its final errors are as large as its P says' },
  nis: { name: 'pooled NIS', term: 'pooled-nis', expected: 3, digits: 3, what: 'its innovations are as large as S predicts' },
};

/** Why a filter's P comes out too small, by the filter's name. */
const TOO_SMALL = {
  ekf: 'its one linearisation per sample makes P a little too small',
  iekf: 'its linearisation, even iterated, leaves P a little too small',
  ukf: 'its sigma points only approximate the curved model, leaving P a little too small',
};
const tooSmall = (filter) => TOO_SMALL[filter.name] ?? 'its P is a little smaller than its errors';

/** What a check's ✓ or ✗ means, in a sentence, from the run's numbers. */
function verdict(key, c, filter, runs) {
  const k = CHECKS[key];
  const band = `${fixed(c.low, k.digits)}–${fixed(c.high, k.digits)}`;
  const head = `${filter.label}: ${k.name} ${fixed(c.value, k.digits)} ${c.within ? '✓ inside' : `✗ ${c.value > c.high ? 'above' : 'below'}`} its 95% band ${band} around ${k.expected}`;
  if (c.within) return `${head}: over these ${runs} the ${filter.label} is consistent, ${k.what}.`;
  const off = `${fixed(Math.abs(c.value / k.expected - 1) * 100, 1)}%`;
  if (c.value < c.low) return `${head}, ${off} below: the ${filter.label} is under-confident, its P larger than the errors it makes.`;
  return `${head}, ${off} above: the ${filter.label} is slightly over-confident (${tooSmall(filter)}), which the band, tight over ${runs}, detects.`;
}

/** The table from the batch's rows, two lines a row: a filter under its
 *  strategy, a band under its value and verdict; an ANEES or a pooled NIS
 *  out of its band is marked, and each mark, a link to its glossary entry,
 *  says in its tooltip what it means. Under the table, what each filter's
 *  marks come to, once. */
function mcTable(s, rows) {
  const filters = filterChoices(s);
  const chosen = filters.find((f) => f.name === s.mc.config.filters[0]);
  const filterOf = (r) => (r.filter ? filters.find((f) => f.label === r.filter) : chosen);
  const runs = count(s.mc.config.runs, 'run');
  const band = (key, r) => {
    const c = r[key];
    const mark = el('a', { class: 'term verdict', href: `#glossary-${CHECKS[key].term}` }, c.within ? '✓' : '✗');
    return el('td', { class: c.within ? null : 'bad' }, `${fixed(c.value, CHECKS[key].digits)} `, mark, tipFor(mark, verdict(key, c, filterOf(r), runs)),
      el('span', { class: 'band' }, ` (${fixed(c.low, CHECKS[key].digits)}–${fixed(c.high, CHECKS[key].digits)})`));
  };
  $('mc-table').tBodies[0].replaceChildren(...rows.map((r) => el('tr', {},
    el('th', { scope: 'row' }, r.strategy, r.filter ? el('span', { class: 'filter' }, ` · ${r.filter}`) : null),
    el('td', {}, r.mean_contacts === null ? '—' : fixed(r.mean_contacts, 2)),
    el('td', {}, String(r.median_contacts)),
    el('td', {}, String(r.max_contacts)),
    el('td', {}, `${fixed(r.not_identified_percent, 2)}%`),
    band('nees', r),
    band('nis', r),
    el('td', {}, `≤ ${fixed(r.worst_error_sigma, 2)}`),
    el('td', {}, `${fixed(r.ms_per_run, 2)} ms`))));
  $('mc-verdicts').replaceChildren(...filters.filter((f) => rows.some((r) => filterOf(r) === f)).map((f) => {
    const own = rows.filter((r) => filterOf(r) === f);
    const out = Object.keys(CHECKS).map((key) => [key, own.filter((r) => !r[key].within)]).filter(([, bad]) => bad.length > 0);
    if (out.length === 0) return el('li', {}, `${f.label}: ANEES and pooled NIS ✓ inside their bands for every strategy: consistent over ${runs}.`);
    const parts = out.map(([key, bad]) => `${CHECKS[key].name} ✗ for ${bad.length} of ${own.length} strategies (${bad.map((r) => fixed(r[key].value, CHECKS[key].digits)).join(', ')} where a consistent filter averages ${CHECKS[key].expected})`);
    const over = out.some(([key, bad]) => bad.some((r) => r[key].value > r[key].high));
    const meaning = over
      ? `slightly over-confident: ${tooSmall(f)}, so its NEES and NIS sit just above their expectations, and the bands, tight over ${runs}, detect it`
      : 'under-confident: its P is larger than the errors it makes';
    return el('li', {}, `${f.label}: ${parts.join('; ')}: ${meaning}.`);
  }));
}

/** The last batch's histogram, sized to its box. */
export function showHistogram(s) {
  if (!s.mc.result) return;
  const c = $('mc-histogram');
  const dpr = window.devicePixelRatio || 1;
  const box = c.parentElement.getBoundingClientRect();
  c.width = Math.max(1, Math.round(box.width * dpr));
  c.height = Math.max(1, Math.round(box.height * dpr));
  const label = (name) => filterChoices(s).find((f) => f.name === name)?.label ?? name;
  attempt(s, () => drawHistogram(c, s.mc.result, sceneLook(s, look(s, dpr)), label));
}

/** Stop every worker and forget the batch; `message` (unless null) goes in
 *  the status line, an error when `field` (the input at fault, or the button)
 *  is given. The results shown stay, as the last batch done. */
function stopMonteCarlo(s, message, field = null) {
  const { mc } = s;
  for (const w of mc.workers) w.terminate();
  mc.workers = [];
  mc.pending.clear();
  mc.batch?.free();
  mc.batch = null;
  if (message !== null) $('mc-status').textContent = message;
  $('mc-status').dataset.error = String(field !== null);
  for (const id of ['mc-runs', 'mc-workers']) $(id).toggleAttribute('aria-invalid', field?.id === id);
  $('mc-results').dataset.stale = 'false';
  mcButtons(s, false);
}

const onWorkers = (n) => (n === 1 ? 'one worker' : `${n} workers`);

/** "1,470 of 3,000 runs": the runs recorded for every strategy and filter, of the batch's. */
function runsDone(mc) {
  const rows = mc.batch.total() / mc.config.runs;
  return `${Math.floor(mc.batch.done() / rows).toLocaleString('en')} of ${count(mc.config.runs, 'run')}`;
}

/** The progress bar, chunk by chunk; the live region in words at the start
 *  and as each quarter of the batch is passed (the end says Done), so that a
 *  screen reader is not read every chunk. */
function mcProgress(mc) {
  const total = mc.batch.total();
  $('mc-progress').max = total;
  $('mc-progress').value = mc.batch.done();
  const quarter = Math.min(3, Math.floor((4 * mc.batch.done()) / total));
  if (quarter === mc.quarter) return;
  mc.quarter = quarter;
  $('mc-status').textContent = `${runsDone(mc)} on ${onWorkers(mc.workers.length)}`;
}

/** Hand the next chunk of runs to a worker. */
function hand(mc, worker) {
  const total = mc.batch.total();
  if (mc.handed >= total) return;
  worker.postMessage({ start: mc.handed, count: mc.chunk });
  mc.handed += mc.chunk;
}

/** Record the chunks that come next in run order; at the last, show the result. */
function recordChunks(s) {
  const { mc } = s;
  const batch = mc.batch;
  let done = batch.done();
  while (mc.pending.has(done)) {
    const chunk = mc.pending.get(done);
    mc.pending.delete(done);
    done = batch.record(chunk);
  }
  mcProgress(mc);
  if (done < batch.total()) return;
  mc.result = batch.result();
  mc.csv = batch.csv();
  const table = batch.table();
  const seconds = (performance.now() - mc.started) / 1000;
  const workers = mc.workers.length;
  const distinct = (key) => new Set(mc.result.strategies.map((r) => r[key])).size;
  const what = `${count(mc.result.runs, 'run')} × ${count(distinct('strategy'), 'strategy', 'strategies')} × ${count(distinct('filter'), 'filter')}`;
  stopMonteCarlo(s, `Done: ${what} in ${seconds < 0.1 ? 'under 0.1' : seconds.toFixed(1)} s on ${onWorkers(workers)}.`);
  $('mc-shown').textContent = `The last batch done: ${what}.`;
  s.measured.monteCarlo = { seconds, workers, fingerprint: mc.result.fingerprint, config: mc.config };
  $('mc-results').hidden = false;
  mcTable(s, table);
  showHistogram(s);
}

function onWorker(s, worker, data) {
  const { mc } = s;
  if (!mc.workers.includes(worker)) return; // a message from a stopped batch
  if (data.type === 'error') {
    stopMonteCarlo(s, data.message, $('mc-run'));
    return;
  }
  if (data.type === 'outcomes') mc.pending.set(data.outcomes.start, data.outcomes);
  // Two chunks in flight, so a worker never waits for the page between them.
  hand(mc, worker);
  if (data.type === 'ready') hand(mc, worker);
  try {
    recordChunks(s);
  } catch (err) {
    stopMonteCarlo(s, checkBroken(s, err) ? '' : err.message, $('mc-run'));
  }
}

/** A whole number from 1 to `most` typed in `input`, or an error naming it. */
function wholeIn(s, input, label, most) {
  const text = input.value.trim();
  const n = Number(text);
  if (/^\d+$/.test(text) && n >= 1 && n <= most) return n;
  stopMonteCarlo(s, `${label} must be a whole number from 1 to ${most.toLocaleString('en')}, got "${text}".`, input);
  return null;
}

/** Start a batch of the runs, strategies and filters chosen, the settings above applied. */
export function runMonteCarlo(s) {
  const { mc } = s;
  const strategies = [...document.querySelectorAll('#mc-strategies input:checked')].map((i) => i.value);
  const filters = [...document.querySelectorAll('#mc-filters input:checked')].map((i) => i.value);
  const runs = wholeIn(s, $('mc-runs'), 'Runs', s.names.limits.max_runs);
  const workers = runs === null ? null : wholeIn(s, $('mc-workers'), 'Workers', MAX_WORKERS);
  if (workers === null) return;
  stopMonteCarlo(s, null);
  const config = { ...s.app.scenarioConfig(), runs, strategies, filters };
  // The page's own batch checks the config and records what the workers make.
  try {
    mc.batch = new MonteCarlo(config);
  } catch (err) {
    stopMonteCarlo(s, checkBroken(s, err) ? '' : err.message, $('mc-run'));
    return;
  }
  const total = mc.batch.total();
  mc.chunk = Math.max(10, Math.min(200, Math.ceil(total / 200)));
  mc.handed = 0;
  mc.quarter = -1;
  mc.started = performance.now();
  mc.config = config;
  $('mc-results').dataset.stale = 'true';
  mcButtons(s, true);
  for (let i = 0; i < Math.min(workers, Math.ceil(total / mc.chunk)); i++) {
    const worker = startWorker();
    worker.onmessage = ({ data }) => onWorker(s, worker, data);
    worker.onerror = (event) => {
      if (mc.workers.includes(worker)) stopMonteCarlo(s, `A Monte Carlo worker failed: ${event.message}`);
    };
    // The single-file page hands over the module it compiled; workers of a served page fetch it.
    worker.postMessage({ config, wasm: globalThis.contactEkfWasm });
    mc.workers.push(worker);
  }
  mcProgress(mc);
}

export function cancelMonteCarlo(s) {
  if (s.mc.batch) stopMonteCarlo(s, `Cancelled after ${runsDone(s.mc)}.`);
}

export function exportMonteCarlo(s) {
  download('contact-ekf-monte-carlo.csv', s.mc.csv, 'text/csv');
}
