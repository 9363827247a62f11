// The WebAssembly boundary under hostile input, one regression test per
// class of fault a fuzzer found: nothing traps, nothing poisons the
// instance, every error is an Error naming what is wrong, every result is
// finite, and the module works after every thrown error.
const test = require('node:test');
const assert = require('node:assert');
const m = require('../../pkg-node/contact_ekf.js');

const ok = () => assert.strictEqual(m.runScenario({ preset: 'paper-seq1' }).identified, true);
/** `f` throws an Error (not a trap) whose message matches `pattern`. */
function refuses(f, pattern, type = Error) {
  let thrown;
  try {
    f();
  } catch (err) {
    thrown = err;
  }
  assert.ok(thrown !== undefined, `accepted: expected ${pattern}`);
  assert.ok(!(thrown instanceof WebAssembly.RuntimeError), `trapped: ${thrown.message}`);
  assert.ok(thrown instanceof type, `${thrown.constructor.name}: ${thrown.message}`);
  assert.match(thrown.message, pattern);
  assert.strictEqual(m.hasPanicked(), false);
  return thrown;
}

test('1. throwing getters and Proxy traps are errors, and never poison the instance or an App', () => {
  const hostile = [
    { get truth() { throw new Error('boom'); } },
    new Proxy({}, { ownKeys() { throw new Error('trap'); } }),
    new Proxy({}, { getOwnPropertyDescriptor() { throw new Error('trap'); }, ownKeys: () => ['seed'] }),
    { measurements: [new Proxy(new Uint8Array(12), { get() { throw new Error('trap'); } })] },
    (() => { const r = Proxy.revocable({}, {}); r.revoke(); return r.proxy; })(),
  ];
  for (let i = 0; i < 600; i++) {
    const e = refuses(() => m.runScenario(hostile[i % hostile.length]), /threw|could not be read|cannot/);
    assert.ok(typeof e.path === 'string');
  }
  ok();
  const app = new m.App();
  for (let i = 0; i < 50; i++) {
    refuses(() => app.loadRecorded(hostile[0]), /reading it threw boom/);
    refuses(() => app.replay(hostile[1], []), /threw/);
    refuses(() => app.applyMove(hostile[2]), /threw|could not/);
  }
  assert.match(app.state().status.main, /^Contact 1/);
  assert.strictEqual(app.step(1), 1);
});

test('2. nesting deeper than a small fixed depth is refused before recursing, also through a link', () => {
  let deep = [];
  for (let i = 0; i < 5000; i++) deep = [deep];
  refuses(() => m.runScenario({ moves: deep }), /nested deeper than 32 levels/);
  const app = new m.App();
  refuses(() => app.replay({}, deep), /nested deeper than 32 levels/);
  refuses(() => app.replay(JSON.parse('{"truth":' + '{"a":'.repeat(3000) + '1' + '}'.repeat(3001)), []), /nested deeper/);
  ok();
});

test('3. arguments of the wrong type are TypeErrors naming the argument', () => {
  refuses(() => m.parseWrenchCsv(123), /^text must be a string, got a number$/, TypeError);
  refuses(() => m.parseWrenchCsv({ length: -1 }), /^text must be a string, got an object$/, TypeError);
  const app = new m.App();
  refuses(() => app.setSetting('seed', 5), /^text must be a string, got a number$/, TypeError);
  refuses(() => app.loadPreset(123), /^name must be a string, got a number$/, TypeError);
  refuses(() => app.step('3'), /^n must be a number, got a string$/, TypeError);
  refuses(() => app.drawTraces({}, 1), /^canvas must be an HTMLCanvasElement, got an object$/, TypeError);
  const big = { length: 2 ** 28 };
  refuses(() => m.filterContact(big, big, big, 1, 0.0125, 0.1285, true), /^prior must be a Float64Array or an array of numbers/, TypeError);
  refuses(() => m.filterContact(new Float64Array(42), new Float64Array(6), [], '1', 0.0125, 0.1285, true), /turn_sign must be a number/, TypeError);
  ok();
});

test('4. a huge input is refused before it is copied', () => {
  const e = refuses(() => m.runScenario({ bogus: new Array(7e7) }), /holds more than 15000000 values/);
  assert.strictEqual(e.path, 'bogus');
  refuses(() => m.runScenario({ bogus: 1 }), /unknown field `bogus`/, TypeError);
  refuses(() => m.parseWrenchCsv('x'.repeat(60 * 1024 * 1024)), /^text must be at most 52428800 characters long/);
  ok();
});

test('5. work and memory budgets refuse, with the product and the limit, what would run out of memory', () => {
  const e = refuses(() => m.runScenario({ samples_per_contact: 1e6, max_contacts: 1000, record_trace: true }),
    /samples_per_contact must keep samples per contact × max_contacts at most 200,000 .*got 1,000,000 × 1,000 = 1,000,000,000/);
  assert.strictEqual(e.kind, 'budget');
  assert.strictEqual(e.path, 'samples_per_contact');
  refuses(() => m.runScenario({ samples_per_contact: 1e6, max_contacts: 1000 }), /at most 2,000,000 \(the work of one run\)/);
  refuses(() => new m.MonteCarlo({ runs: 100000, strategies: ['random', 'greedy', 'eigen'], samples_per_contact: 100000 }),
    /runs must keep runs × the work of one run of every row at most 200,000,000 EKF samples/);
  // After all that, a 100,000-row file still reads.
  const rows = Array.from({ length: 100000 }, (_, k) => `0,${-3.3 + (k % 7) * 1e-3},-3.7,0.34,0,0`).join('\n');
  assert.strictEqual(m.parseWrenchCsv(`Fx,Fy,Fz,Mx,My,Mz\n${rows}\n`)[0].length, 100000);
  ok();
});

test('6. counts past 32 bits neither wrap nor half-run', () => {
  refuses(() => m.runMonteCarlo({ runs: 10, strategies: Array(43000).fill('random') }), /strategies must name from 1 to 4 strategies, got 43000/);
  const app = new m.App();
  assert.strictEqual(app.step(2 ** 32), 200);
  assert.match(app.state().status.main, /^Contact 1 done/);
  refuses(() => app.step(-1), /^n must be a whole number ≥ 0, got -1$/);
  refuses(() => app.setSetting('samples', '4294967496'), /^Samples per contact must be a whole number from 2 to 2000, got "4294967496"$/);
  const batch = new m.MonteCarlo({ runs: 3 });
  assert.strictEqual(batch.step(2 ** 32), 3);
});

test('7. results hold finite numbers only; extreme values are refused by name', () => {
  refuses(() => m.runScenario({ measurements: [[[0, 1e308, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0]]] }), /measurements\[0\]\[0\]\[1\] \(Fy\) must lie within ±1e6, got 1e308/);
  refuses(() => m.runScenario({ measurements: [[[0, 1, 0, 1e308, 0, 0], [0, 1, 0, 0, 0, 0]]] }), /\(Mx\) must lie within ±1e6/);
  refuses(() => m.runScenario({ measurement_sigma: [1e300, 1, 1, 1, 1, 1] }), /measurement_sigma\[0\] \(Fx\) must lie within ±1e6, got 1e300/);
  refuses(() => m.runScenario({ mismatch: { compliance_deg_per_newton: 0, sensor_bias: [1e300, 0, 0, 0, 0, 0] } }), /sensor_bias\[0\] \(Fx\) must lie within ±1e6/);
  refuses(() => m.runScenario({ noise_sigma: [1e200, 0.2, 0.2, 0.01, 0.01, 0.01] }), /noise_sigma\[0\] \(Fx\) must lie within ±1e6/);
  refuses(() => m.runScenario({ prior_sigma: { force: 1e200 } }), /prior_sigma\.force must square to a finite, non-zero variance, got 1e200/);
  const finite = (v) => (typeof v === 'number' ? Number.isFinite(v) : v === null || typeof v !== 'object' || Object.values(v).every(finite));
  for (const strategy of ['random', 'greedy', 'eigen']) {
    const r = m.runScenario({ strategy, seed: 3, record_trace: true });
    assert.ok(finite(r), strategy);
  }
  const app = new m.App();
  app.finishContact();
  assert.ok(app.state().moves.every((b) => /^(\+\d+\.\d)?$/.test(b.gain)));
});

test('8. a covariance that is not one never counts as information', () => {
  for (let seed = 0; seed < 20; seed++) {
    let r;
    try {
      r = m.runScenario({ seed, mismatch: { compliance_deg_per_newton: 0, sensor_bias: [0, 1e5, 0, 0, 0, 0] } });
    } catch (err) {
      assert.ok(!(err instanceof WebAssembly.RuntimeError));
      assert.match(err.message, /P is no longer a covariance|not positive|cannot rank/);
      continue;
    }
    for (const c of r.contacts) {
      c.covariance.forEach((row, i) => assert.ok(row[i] > 0, `seed ${seed}: P[${i}][${i}] = ${row[i]}`));
    }
    assert.strictEqual(r.consistency.consistent, false, 'a 100 kN bias is flagged');
  }
  ok();
});

test('9. a run that cannot go on says so, and a failed step keeps nothing', () => {
  // Readings 500,000 times noisier than R says: the filter diverges at the
  // first contact, and the run stops there, saying so, before the greedy
  // strategy would rank moves on nonsense.
  const wild = m.runScenario({ strategy: 'greedy', noise_sigma: [0.2, 0.2, 1e5, 0.01, 0.01, 0.01], measurement_sigma: [0.2, 0.2, 0.2, 0.01, 0.01, 0.01] });
  assert.strictEqual(wild.status, 'diverged');
  assert.strictEqual(wild.identified, false);
  assert.strictEqual(wild.contacts_used, 1);
  assert.match(wild.status_note, /^The estimate has left every physical range: /);
  // A sensor bias of 1 MN breaks the filter at sample 6 of the first contact.
  const app = new m.App();
  app.replay({ seed: 0, mismatch: { compliance_deg_per_newton: 0, sensor_bias: [0, 1e6, 0, 0, 0, 0] } }, []);
  assert.strictEqual(app.step(3), 3);
  const before = app.state();
  const e = refuses(() => app.step(10), /^contact 1, sample 6: the innovation variance of channel Mx is -1\.7\d*e-2, not positive/);
  assert.strictEqual(e.kind, 'numerical');
  assert.deepStrictEqual(app.state(), before, 'the failed step kept none of the samples before the failure');
  refuses(() => app.nextContact(), /^contact 1, sample 6: /);
  assert.deepStrictEqual(app.state(), before);
  // A batch in which every run fails throws, with the first failure.
  refuses(() => m.runMonteCarlo({ runs: 4, strategies: ['scripted'], moves: [{ tilt_deg: 60 }], truth_ranges: { alpha_deg: [40, 50] } }),
    /^every run of the batch failed; the first: run 1: moves\[0\]: Tilt \+60° takes the true contact angle α to 100\.4°, outside \(0°, 90°\)$/);
});

test('10. junk is refused: extra items, states by position, extra range ends', () => {
  refuses(() => m.runScenario({ noise_sigma: [0.2, 0.2, 0.2, 0.01, 0.01, 0.01, 'junk', {}] }), /^noise_sigma: expected 6 items, got 8$/, TypeError);
  refuses(() => m.runScenario({ truth: [5, 38, 7, 3, 0.0093, 0.0074] }), /^truth: invalid type: sequence, expected an object$/, TypeError);
  refuses(() => m.runMonteCarlo({ runs: 5, truth_ranges: { force: [3, 8, 'junk'] } }), /truth_ranges\.force: expected 2 items, got 3/, TypeError);
});

test('11. CSV exports hold no NaN, links keep recorded data recorded, traces stay within budget', () => {
  const batch = new m.MonteCarlo({ runs: 3, max_contacts: 1 });
  batch.step(10);
  assert.ok(!batch.csv().includes('NaN'));
  const rows = Array.from({ length: 50 }, (_, k) => [0, -3.3 + (k % 5) * 1e-2, -3.7 - (k % 3) * 1e-2, 0.34 + (k % 4) * 1e-3, 0, 0]);
  const app = new m.App();
  app.replay({ measurements: [rows], moves: [] }, []);
  assert.strictEqual(app.linkState().recorded, true);
  assert.strictEqual(app.state().mode, 'recorded');
  // The largest run the page may keep traces of (from a link: its inputs
  // offer fewer samples) still exports.
  const big = new m.App();
  big.replay({ samples_per_contact: 20000 }, []);
  while (big.nextContact()) big.finishContact();
  assert.ok(big.tracesCsv().length > 0);
  assert.ok(big.result().contacts.length >= 1);
});

test('12. a Monte Carlo chunk with forged numbers is refused whole, and the batch stays as it was', () => {
  const config = { runs: 5, seed: 2 };
  const worker = new m.MonteCarlo(config);
  const page = new m.MonteCarlo(config);
  const chunk = worker.outcomes(0, 5);
  const before = JSON.stringify(page.result());
  // Twelve numbers a run: seconds, status, contact, six squared errors, NEES, NIS sum, samples.
  const forge = (k, v) => ({ ...chunk, numbers: Float64Array.from(chunk.numbers, (x, i) => (i === 12 + k ? v : x)) });
  for (const [k, v, pattern] of [
    [10, NaN, /runs\[1\]\.nis must be from 0 to 1e100, got NaN/],
    [10, -1e306, /runs\[1\]\.nis must be from 0 to 1e100/],
    [10, 1e308, /runs\[1\]\.nis must be from 0 to 1e100/],
    [11, 4294967295, /runs\[1\]\.samples must be at most 2000/],
    [3, Infinity, /runs\[1\]\.squared_error\[0\] must be from 0 to 1e100/],
  ]) {
    refuses(() => page.record(forge(k, v)), pattern);
    assert.strictEqual(page.done(), 0);
  }
  assert.strictEqual(JSON.stringify(page.result()), before);
  assert.strictEqual(page.record(chunk), 5);
  const csv = page.csv();
  assert.ok(!/NaN|inf/i.test(csv), csv);
  worker.free();
  page.free();
});

test('13. a value with too much text is refused by the copier, before any of it enters the module', () => {
  // 500 million characters that serde would only refuse as an unknown field after copying them in.
  const bogus = new Array(50000).fill('\u0800'.repeat(10000));
  refuses(() => m.runScenario({ bogus }), /bogus\[99\]: holds more than 1000000 characters of strings and keys in all/);
  refuses(() => new m.MonteCarlo({ runs: 1, bogus }), /holds more than 1000000 characters/);
  ok();
});

test('14. the batch filter\'s work, which grows with the square of the contacts, counts against the budget', () => {
  // Each sample re-solves over every contact so far: 40 samples × 1000
  // contacts is 200 million EKF samples of work, not 40,000.
  const batch = { filter: 'batch', samples_per_contact: 40, max_contacts: 1000, tolerance: { force: 1e-150 } };
  const e = refuses(() => m.runScenario(batch), /max_contacts must keep the run's work at most 10,000,000 EKF samples.*= 200,200,000/);
  assert.strictEqual(e.kind, 'budget');
  refuses(() => m.explainSample(batch, 1, 1), /run's work at most 10,000,000/);
  refuses(() => new m.MonteCarlo({ runs: 1, filters: ['batch'], samples_per_contact: 200, max_contacts: 1000, tolerance: { force: 1e-150 } }),
    /max_contacts must keep the run's work at most 10,000,000 EKF samples.*200 samples × 1000 contacts with the batch filter = 1,001,000,000/);
  // The EKF's work on the same run is linear, and it runs.
  const ekf = m.runScenario({ ...batch, filter: 'ekf', max_contacts: 50 });
  assert.strictEqual(ekf.contacts.length, 50);
  ok();
});

test('15. nonsense is never identified: a run whose estimate leaves every physical range has diverged, and stops', () => {
  const r = m.runScenario({ preset: 'paper-seq1', mismatch: { sensor_bias: [0, 1e5, 0, 0, 0, 0] }, samples_per_contact: 20 });
  assert.deepStrictEqual([r.identified, r.status, r.identified_at, r.contacts_used], [false, 'diverged', null, 1]);
  assert.match(r.status_note, /α = 2\.44e5° lies outside −180…180°/);
  const mc = m.runMonteCarlo({ runs: 5, preset: 'paper-seq1', mismatch: { sensor_bias: [0, 1e5, 0, 0, 0, 0] }, samples_per_contact: 20 });
  assert.ok(mc.strategies.every((s) => s.identified === 0), JSON.stringify(mc.strategies.map((s) => s.identified)));
  ok();
});
