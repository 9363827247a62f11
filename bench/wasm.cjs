// One contact in WebAssembly under Node, on the data that `cargo bench
// --bench contact` wrote: through filterContact (typed arrays in and out),
// and through runScenario end to end as recorded data (config read, filter,
// classification, result object), with the samples as nested arrays and as
// one Float64Array. Prints the median time of one call of each and writes
// them beside the data.
'use strict';
const fs = require('fs');
const path = require('path');
const { filterContact, runScenario } = require(process.env.CONTACT_EKF_PKG ?? '../pkg-node/contact_ekf.js');

const file = path.join(__dirname, '..', 'target', 'bench', 'contact.json');
const data = JSON.parse(fs.readFileSync(file, 'utf8'));
const prior = Float64Array.from(data.prior);
const samples = Float64Array.from(data.samples);
const variances = Float64Array.from(data.variances);
const [r, l] = data.geometry;
const run = () => filterContact(prior, samples, variances, data.turn_sign, r, l, true);
const through = (filter) => () => filterContact(prior, samples, variances, data.turn_sign, r, l, true, filter);

const out = run();
const rel = (a, b) => {
  let num = 0, den = 0;
  for (let i = 0; i < a.length; i++) { num += (a[i] - b[i]) ** 2; den += b[i] ** 2; }
  return Math.sqrt(num / den);
};
const dx = rel(out.slice(0, 6), data.literal.slice(0, 6));
const dP = rel(out.slice(6), data.literal.slice(6));
const sameBits = out.every((v, i) => Object.is(v, data.native[i]));

/** The median time of one call of each of `fs`, in µs, over 31 batches of
 *  `n` calls each, the batches of the functions interleaved so that the
 *  machine's drift touches them alike. */
function medians(fs, n) {
  for (const f of fs) for (let i = 0; i < 4 * n; i++) f(); // warm up the JIT tiers
  const times = fs.map(() => []);
  for (let b = 0; b < 31; b++) {
    fs.forEach((f, k) => {
      const t = process.hrtime.bigint();
      for (let i = 0; i < n; i++) f();
      times[k].push(Number(process.hrtime.bigint() - t) / 1e3 / n);
    });
  }
  return times.map((t) => t.sort((a, b) => a - b)[15]);
}

// The same contact as recorded data: R fixed to the same variances, the
// default prior (which is the one the data were filtered from).
const rows = [];
for (let k = 0; k < samples.length; k += 6) rows.push(Array.from(samples.subarray(k, k + 6)));
const sigma = Array.from(variances, (v) => Math.sqrt(v));
const nested = { measurements: [rows], moves: [], measurement_sigma: sigma };
const typed = { measurements: [samples], moves: [], measurement_sigma: sigma };
const scenario = runScenario(typed);
const fromScenario = [...Object.values(scenario.contacts[0].estimate)];
const sameEstimate = Math.abs(fromScenario[0] - out[0]) < 1e-9 * Math.abs(out[0]);

const [us, typedUs, nestedUs] = medians([run, () => runScenario(typed), () => runScenario(nested)], 500);
console.log(`wasm (Node ${process.version}), one contact of ${samples.length / 6} samples:`);
console.log(`  filterContact         ${us.toFixed(2).padStart(8)} µs  (budget 25 µs)`);
console.log(`  runScenario, arrays   ${nestedUs.toFixed(2).padStart(8)} µs  end to end, ${(nestedUs / us).toFixed(2)}× the filter (budget ≤ 3×)`);
console.log(`  runScenario, typed    ${typedUs.toFixed(2).padStart(8)} µs  end to end, ${(typedUs / us).toFixed(2)}× the filter (budget ≤ 3×)`);
console.log(`  relative difference   x ${dx.toExponential(1)}, P ${dP.toExponential(1)} against the literal equations`);
console.log(`  same bits as native   ${sameBits}; runScenario's estimate the same: ${sameEstimate}`);
// The other filters on the same contact, and the batch estimate over the
// four recorded contacts of the paper's sequence 1 (a solve after every sample).
const csv = fs.readFileSync(path.join(__dirname, '..', 'tests', 'data', 'paper-seq1.csv'), 'utf8');
const { parseWrenchCsv } = require(process.env.CONTACT_EKF_PKG ?? '../pkg-node/contact_ekf.js');
const four = { measurements: parseWrenchCsv(csv), moves: ['turn', { tilt_deg: 26 }, 'reverse'], filter: 'batch' };
const [ekfUs, iekfUs, ukfUs, batchUs, fourUs] = medians(
  [run, through('iekf'), through('ukf'), through('batch'), () => runScenario(four)], 50);
console.log(`  iterated EKF           ${iekfUs.toFixed(2).padStart(8)} µs  ${(iekfUs / ekfUs).toFixed(2)}× the EKF (budget ≤ 3×)`);
console.log(`  UKF                    ${ukfUs.toFixed(2).padStart(8)} µs  ${(ukfUs / ekfUs).toFixed(2)}× the EKF`);
console.log(`  batch MAP, one contact ${batchUs.toFixed(2).padStart(8)} µs  (one solve)`);
console.log(`  batch MAP, 4 contacts  ${(fourUs / 1000).toFixed(3).padStart(8)} ms  runScenario on paper-seq1.csv, a solve after each of its 800 samples (budget ≤ 5 ms)`);
// filterpy's UKF runs the same contact (bench/filterpy_ukf.py reads this).
const P = Array.from(prior.subarray(6));
fs.writeFileSync(path.join(path.dirname(file), 'ukf.json'), JSON.stringify({
  geometry: data.geometry, ukf: [1, 2, 0], wasm_us: ukfUs, wasm: Array.from(through('ukf')()),
  contacts: [{ prior_x: Array.from(prior.subarray(0, 6)), prior_P: P, s: data.turn_sign, r: Array.from(variances), samples: Array.from(samples) }],
}));
data.wasm_us = us;
data.scenario_us = typedUs;
data.scenario_nested_us = nestedUs;
data.wasm = Array.from(out);
fs.writeFileSync(file, JSON.stringify(data));
