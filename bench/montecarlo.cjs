// 10,000 Monte Carlo runs of the random strategy (200 samples a contact) in
// WebAssembly under Node, and the three strategies compared on 2,000 runs.
'use strict';
const { runMonteCarlo } = require('../pkg-node/contact_ekf.js');

runMonteCarlo({ runs: 200 }); // warm up
const times = [];
let result;
for (let i = 0; i < 3; i++) {
  const t = process.hrtime.bigint();
  result = runMonteCarlo({ runs: 10000, strategies: ['random'] });
  times.push(Number(process.hrtime.bigint() - t) / 1e9);
}
times.sort((a, b) => a - b);
const random = result.strategies[0];
const contacts = random.histogram.reduce((n, c, k) => n + c * k, 0) + (random.runs - random.identified) * result.max_contacts;
console.log('Monte Carlo in wasm (Node), 10,000 runs of the random strategy:');
console.log(`  time                   ${times[1].toFixed(2)} s, median of 3 (budget 2 s); ${contacts} contacts, ${(times[1] / contacts * 1e6).toFixed(1)} µs a contact`);
const t = process.hrtime.bigint();
const compared = runMonteCarlo({ runs: 2000, strategies: ['random', 'greedy', 'eigen'] });
const seconds = Number(process.hrtime.bigint() - t) / 1e9;
console.log(`  random, greedy, eigen on the same 2,000 runs (${seconds.toFixed(2)} s):`);
for (const s of compared.strategies) {
  console.log(`    ${s.strategy.padEnd(7)} mean ${s.mean_contacts.toFixed(2)} contacts, median ${s.median_contacts}, ` +
    `max ${s.max_contacts_needed}, not identified ${(100 * s.not_identified).toFixed(2)}%, ` +
    `mean NEES ${s.nees.value.toFixed(2)} in [${s.nees.low.toFixed(2)}, ${s.nees.high.toFixed(2)}]: ${s.nees.within}`);
}
