// The config reader's speed: a config with 2,000,000 recorded samples (ten
// contacts of 200,000 rows of six numbers) read whole and refused by its one
// unknown key, so that only the reading is timed. Nested arrays (as
// parseWrenchCsv gives them) and one Float64Array per contact.
//   make pkg-node && node bench/reader.cjs
const { runScenario } = require(process.env.PKG || '../pkg-node/contact_ekf.js');

const contacts = 10;
const rows = 200_000;
const nested = [];
const typed = [];
for (let c = 0; c < contacts; c++) {
  const contact = [];
  const flat = new Float64Array(rows * 6);
  for (let i = 0; i < rows; i++) {
    const row = [0.01 * i, -4 + c, -3, 0.1, 0.001 * c, 0];
    contact.push(row);
    flat.set(row, i * 6);
  }
  nested.push(contact);
  typed.push(flat);
}
const moves = Array.from({ length: contacts - 1 }, () => 'reverse');

const time = (measurements) => {
  const t = process.hrtime.bigint();
  try {
    runScenario({ bogus: 1, measurements, moves });
    throw new Error('the config was not refused');
  } catch (err) {
    if (!/bogus/.test(err.message)) throw err;
  }
  return Number(process.hrtime.bigint() - t) / 1e6;
};
const median = (xs) => xs.slice().sort((a, b) => a - b)[xs.length >> 1];
for (const [name, m] of [['nested arrays', nested], ['Float64Array', typed]]) {
  time(m);
  const runs = Array.from({ length: 7 }, () => time(m));
  console.log(`${name}: ${median(runs).toFixed(0)} ms for 2,000,000 samples (median of 7; ${runs.map((x) => x.toFixed(0)).join(', ')})`);
}

// One contact of 200 samples, the size bench/wasm.cjs runs end to end.
const small = nested[0].slice(0, 200);
const smallTyped = typed[0].slice(0, 1200);
for (const [name, m] of [['nested arrays', [small]], ['Float64Array', [smallTyped]]]) {
  const batch = () => {
    const t = process.hrtime.bigint();
    for (let k = 0; k < 200; k++) {
      try {
        runScenario({ bogus: 1, measurements: m, moves: [] });
      } catch (_) {
        // refused by its unknown key, as intended
      }
    }
    return Number(process.hrtime.bigint() - t) / 1e3 / 200;
  };
  batch();
  const runs = Array.from({ length: 15 }, batch);
  console.log(`${name}: ${median(runs).toFixed(1)} µs for one contact of 200 samples (median of 15 batches of 200)`);
}
