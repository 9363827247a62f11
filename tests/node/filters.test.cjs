// The four filters through the WebAssembly API: runScenario and
// filterContact take `filter`, runMonteCarlo compares `filters` on the same
// runs, the App races them, and bad values are refused by name.
const test = require('node:test');
const assert = require('node:assert');
const { App, filterContact, runScenario, runMonteCarlo } = require('../../pkg-node/contact_ekf.js');

const FILTERS = ['ekf', 'iekf', 'ukf', 'batch'];

test('the file of pinned runs holds every filter, simulated and recorded', () => {
  const pinned = require('../data/fingerprints.json');
  for (const f of FILTERS.slice(1)) {
    assert.ok(pinned.some((e) => e.config?.filter === f && !e.csv), `${f}, simulated`);
    assert.ok(pinned.some((e) => e.config?.filter === f && e.csv), `${f}, recorded`);
  }
  assert.ok(pinned.some((e) => e.monte_carlo?.filters?.length === 4));
});

test('runScenario says which filter ran, and each agrees on paper sequence 1 within its σ', () => {
  const results = FILTERS.map((filter) => runScenario({ preset: 'paper-seq1', filter }));
  for (const [k, r] of results.entries()) {
    assert.strictEqual(r.filter, FILTERS[k]);
    assert.ok(r.identified);
  }
  const alpha = results.map((r) => r.contacts.at(-1).estimate.alpha_deg);
  const sd = results[0].contacts.at(-1).std.alpha_deg;
  assert.ok(Math.max(...alpha) - Math.min(...alpha) < sd, `final α ${alpha} against σ ${sd}`);
});

test('filterContact runs one contact through each filter, and refuses an unknown one', () => {
  const run = runScenario({ preset: 'paper-seq1', record_trace: false, max_contacts: 1, moves: [] });
  const c = run.contacts[0];
  const prior = [4.5, 36, 5, 3, 0, 0].map((v, i) => (i >= 1 && i <= 3 ? (v * Math.PI) / 180 : v));
  const P = Array.from({ length: 36 }, (_, k) => (k % 7 === 0 ? [1, 0.0305, 0.0305, 0.0305, 6.4e-5, 6.4e-5][k / 7] : 0));
  const truth = c.truth;
  const samples = [];
  // Readings from the model at the truth, with a fixed wobble.
  const t = (truth.alpha_deg + truth.beta_deg + truth.gamma_deg) * Math.PI / 180;
  for (let k = 0; k < 200; k++) {
    const w = ((k * 7919) % 13) / 13 - 0.5;
    const F = truth.force;
    samples.push(0, -F * Math.cos(t) + 0.1 * w, -F * Math.sin(t) - 0.1 * w,
      F * (Math.cos(t) * (0.1285 + truth.z) - Math.sin(t) * (0.0125 - truth.y)) + 0.005 * w, 0, 0);
  }
  const variances = [1e-4, 0.02, 0.02, 1e-4, 1e-4, 1e-4];
  const out = FILTERS.map((f) => filterContact([...prior, ...P], samples, variances, 1, 0.0125, 0.1285, true, f));
  const theta = out.map((o) => ((o[1] + o[2] + o[3]) * 180) / Math.PI);
  for (const th of theta) assert.ok(Math.abs(th - (t * 180) / Math.PI) < 0.2, `θ ${theta}`);
  assert.deepStrictEqual(Array.from(filterContact([...prior, ...P], samples, variances, 1, 0.0125, 0.1285, true)), Array.from(out[0]));
  assert.throws(() => filterContact([...prior, ...P], samples, variances, 1, 0.0125, 0.1285, true, 'kalman'), /filter: unknown variant `kalman`, expected one of `ekf`, `iekf`, `ukf`, `batch`/);
});

test('runMonteCarlo reports ANEES, NIS and time per run for each filter on the same runs', () => {
  const r = runMonteCarlo({ runs: 20, seed: 3, filters: FILTERS });
  assert.deepStrictEqual(r.strategies.map((s) => s.filter), FILTERS);
  for (const s of r.strategies) {
    assert.strictEqual(s.runs, 20);
    assert.ok(s.nees.dof === 120 && s.nis.dof > 3 * 20 * 600, JSON.stringify(s.nis));
    assert.ok(s.seconds_per_run > 0);
  }
  assert.throws(() => runMonteCarlo({ runs: 5, filters: ['ekf', 'ekf'] }), /filters: "ekf" appears twice/);
  assert.throws(() => runMonteCarlo({ runs: 5, filters: [] }), /filters/);
  assert.throws(() => runMonteCarlo({ runs: 100000, filters: FILTERS }), /a sample costs 1 with the EKF/);
});

test('a bad UKF scaling is refused by name, and nothing runs', () => {
  assert.throws(() => runScenario({ filter: 'ukf', ukf: { alpha: 0 } }), /ukf\.alpha must lie in \(0, 10\], got 0/);
  assert.throws(() => runScenario({ filter: 'ukf', ukf: { kappa: -7 } }), /ukf\.kappa must lie in/);
  assert.throws(() => runScenario({ filter: 'ukf', ukf: { gamma: 1 } }), /ukf\.gamma: unknown field `gamma`/);
});

test('the App races the other filters on its own contacts, level after every step, undo and reset', () => {
  const app = new App();
  app.loadPreset('paper-seq1');
  app.setRace(FILTERS);
  app.step(150);
  let race = app.state().race;
  assert.deepStrictEqual(race.map((r) => r.filter), FILTERS);
  assert.strictEqual(race[0].dash, null);
  assert.strictEqual(new Set(race.slice(1).map((r) => JSON.stringify(r.dash))).size, 3);
  app.finishContact();
  app.nextContact();
  app.finishContact();
  race = app.state().race;
  for (const r of race) {
    assert.strictEqual(r.stopped, null);
    assert.ok(r.nis && r.nees, `${r.filter}: NIS and NEES after two contacts`);
  }
  // The races follow the run back, and a new filter for the run leaves the race as it was.
  app.undoContact();
  app.setSetting('filter', 'batch');
  race = app.state().race;
  assert.deepStrictEqual(race.map((r) => r.filter), ['batch', 'ekf', 'iekf', 'ukf']);
  app.setRace([]);
  assert.deepStrictEqual(app.state().race, []);
  assert.throws(() => app.setRace(['ekf', 'nope']), /filters\[1\]: unknown variant `nope`/);
  app.free();
});
