// explainSample through WebAssembly: every sample of a run, as the literal
// equations take it, equals the running filter's trace after that sample;
// a contact or sample the run does not have is refused by name.
const test = require('node:test');
const assert = require('node:assert');
const { explainSample, runScenario } = require('../../pkg-node/contact_ekf.js');

const DEG = Math.PI / 180;
const KEYS = ['force', 'alpha_deg', 'beta_deg', 'gamma_deg', 'y', 'z'];
const TO_SI = [1, DEG, DEG, DEG, 1, 1];

const relative = (a, b) => {
  let diff = 0;
  let size = 0;
  for (let i = 0; i < a.length; i++) {
    diff += (a[i] - b[i]) ** 2;
    size += b[i] ** 2;
  }
  return Math.sqrt(diff / size);
};

test('every sample of paper sequence 2 equals the running filter after it, to 1e-9', () => {
  const config = { preset: 'paper-seq2' };
  const run = runScenario({ ...config, record_trace: true });
  let worst = 0;
  let samples = 0;
  for (const c of run.contacts) {
    const trace = c.trace.estimate;
    for (let s = 1; s <= trace.force.length; s++) {
      const e = explainSample(config, c.index, s);
      assert.strictEqual(e.contact, c.index);
      assert.strictEqual(e.sample, s);
      const after = KEYS.map((k, i) => trace[k][s - 1] * TO_SI[i]);
      worst = Math.max(worst, relative(e.x_post, after));
      samples++;
    }
  }
  assert.strictEqual(samples, 800);
  assert.ok(worst < 1e-9, `worst relative difference ${worst}`);
});

test('the quantities are 6 numbers and 6×6 nested arrays, in SI units', () => {
  const e = explainSample({ preset: 'paper-seq1' }, 1, 1);
  for (const k of ['x_prior', 'z', 'h', 'innovation', 'x_post']) assert.strictEqual(e[k].length, 6, k);
  for (const k of ['P_prior', 'H', 'R', 'S', 'K', 'P_post']) {
    assert.strictEqual(e[k].length, 6, k);
    for (const row of e[k]) assert.strictEqual(row.length, 6, k);
  }
  // The paper's initial guess: α 36° in radians, the prior σ 10° squared.
  assert.ok(Math.abs(e.x_prior[1] - 36 * DEG) < 1e-12);
  assert.ok(Math.abs(e.P_prior[1][1] - (10 * DEG) ** 2) < 1e-12);
  assert.deepStrictEqual([0, 4, 5].map((c) => e.H[c].every((v) => v === 0)), [true, true, true]);
});

test('a contact or sample the run does not have is refused by name', () => {
  for (const [contact, sample, path, message] of [
    [0, 1, 'contact', 'contact must be a whole number from 1, got 0'],
    [5, 1, 'contact', 'contact must be at most 4, the contacts this run makes, got 5'],
    [1, 201, 'sample', 'sample must lie in 1..=200, got 201'],
    [1.5, 1, 'contact', 'contact must be a whole number ≥ 0, got 1.5'],
  ]) {
    assert.throws(() => explainSample({ preset: 'paper-seq1' }, contact, sample), (err) => err.path === path && err.message === message);
  }
  assert.throws(() => explainSample({ preset: 'paper-seq1' }, '2', 1), TypeError);
  assert.throws(() => explainSample({ noise: 1 }, 1, 1), /noise: unknown field/);
});
