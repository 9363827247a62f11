// One contact through filterContact in WebAssembly under Node, on the data
// that `cargo bench --bench contact` wrote. Prints the median time of one
// call (typed arrays in and out included) and writes it beside the data.
'use strict';
const fs = require('fs');
const path = require('path');
const { filterContact } = require('../pkg-node/contact_ekf.js');

const file = path.join(__dirname, '..', 'target', 'bench', 'contact.json');
const data = JSON.parse(fs.readFileSync(file, 'utf8'));
const prior = Float64Array.from(data.prior);
const samples = Float64Array.from(data.samples);
const variances = Float64Array.from(data.variances);
const [r, l] = data.geometry;
const run = () => filterContact(prior, samples, variances, data.turn_sign, r, l, true);

const out = run();
const rel = (a, b) => {
  let num = 0, den = 0;
  for (let i = 0; i < a.length; i++) { num += (a[i] - b[i]) ** 2; den += b[i] ** 2; }
  return Math.sqrt(num / den);
};
const dx = rel(out.slice(0, 6), data.literal.slice(0, 6));
const dP = rel(out.slice(6), data.literal.slice(6));
const sameBits = out.every((v, i) => Object.is(v, data.native[i]));

for (let i = 0; i < 2000; i++) run(); // warm up the JIT tiers
const times = [];
for (let b = 0; b < 31; b++) {
  const n = 2000;
  const t = process.hrtime.bigint();
  for (let i = 0; i < n; i++) run();
  times.push(Number(process.hrtime.bigint() - t) / 1e3 / n);
}
times.sort((a, b) => a - b);
const us = times[15];
console.log(`wasm (Node ${process.version}), one contact of ${samples.length / 6} samples:`);
console.log(`  filterContact         ${us.toFixed(2).padStart(8)} µs  (budget 25 µs)`);
console.log(`  relative difference   x ${dx.toExponential(1)}, P ${dP.toExponential(1)} against the literal equations`);
console.log(`  same bits as native   ${sameBits}`);
data.wasm_us = us;
data.wasm = Array.from(out);
fs.writeFileSync(file, JSON.stringify(data));
