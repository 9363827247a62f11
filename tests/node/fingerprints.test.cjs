// Every run pinned in tests/data/fingerprints.json (checked natively by
// `cargo test`) gives the same bits through the WebAssembly package:
// scenarios, recorded data (as nested arrays and as Float64Arrays) and
// Monte Carlo batches.
const test = require('node:test');
const assert = require('node:assert');
const fs = require('node:fs');
const path = require('node:path');
const { MonteCarlo, runScenario, runMonteCarlo, parseWrenchCsv } = require('../../pkg-node/contact_ekf.js');

const data = path.join(__dirname, '..', 'data');
const pinned = JSON.parse(fs.readFileSync(path.join(data, 'fingerprints.json'), 'utf8'));

for (const [i, entry] of pinned.entries()) {
  test(`pinned run ${i + 1}: ${JSON.stringify(entry.monte_carlo ?? entry.config)}${entry.csv ? ` on ${entry.csv}` : ''}`, () => {
    if (entry.monte_carlo) {
      assert.strictEqual(runMonteCarlo(entry.monte_carlo).fingerprint, entry.fingerprint);
      // Made in chunks by three batches, as the page's workers make them, in
      // an order of their own, and recorded in run order by a fourth.
      const makers = [0, 1, 2].map(() => new MonteCarlo(entry.monte_carlo));
      const page = new MonteCarlo(entry.monte_carlo);
      const chunks = [];
      for (let start = 0, k = 0; start < page.total(); start += 23, k++) chunks.push(makers[k % 3].outcomes(start, 23));
      const waiting = new Map(chunks.reverse().map((c) => [c.start, c]));
      while (waiting.has(page.done())) page.record(waiting.get(page.done()));
      assert.strictEqual(page.done(), page.total());
      assert.strictEqual(page.result().fingerprint, entry.fingerprint);
      for (const m of [...makers, page]) m.free();
      return;
    }
    if (!entry.csv) {
      assert.strictEqual(runScenario(entry.config).fingerprint, entry.fingerprint);
      return;
    }
    const measurements = parseWrenchCsv(fs.readFileSync(path.join(data, entry.csv), 'utf8'));
    assert.strictEqual(runScenario({ ...entry.config, measurements }).fingerprint, entry.fingerprint);
    // One flat Float64Array per contact reads the same.
    const flat = measurements.map((rows) => Float64Array.from(rows.flat()));
    assert.strictEqual(runScenario({ ...entry.config, measurements: flat }).fingerprint, entry.fingerprint);
  });
}

test('the file pins greedy, eigen, recorded data and Monte Carlo runs', () => {
  const strategies = new Set(pinned.map((e) => e.config?.strategy));
  assert.ok(strategies.has('greedy') && strategies.has('eigen'));
  assert.ok(pinned.some((e) => e.csv));
  assert.ok(pinned.some((e) => e.monte_carlo));
});
