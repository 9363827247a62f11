// The reader's bulk path for rows of numbers (recorded measurements, read 64
// rows at a time) says what the item-by-item path says about a bad row,
// wherever in the contact it is, and refuses a huge contact by its count
// before copying it.
const test = require('node:test');
const assert = require('node:assert');
const m = require('../../pkg-node/contact_ekf.js');

const row = (i) => [0.01 * i, -4, -3, 0.1, 0.001, 0];
const contact = (change) => {
  const rows = Array.from({ length: 200 }, (_, i) => row(i));
  change(rows);
  return rows;
};
const refused = (measurements) => {
  try {
    m.runScenario({ measurements: [measurements], moves: [] });
  } catch (e) {
    assert.ok(!(e instanceof WebAssembly.RuntimeError), e.message);
    return e;
  }
  assert.fail('accepted');
};

test('a bad row is named by its place, in any chunk of rows', () => {
  const cases = [
    [(r) => { r[69] = [1, , 3, 4, 5, 6]; }, /^measurements\[0\]\[69\]\[1\]: invalid type: unit value, expected f64$/],
    [(r) => { r[100][2] = '3'; }, /^measurements\[0\]\[100\]\[2\]: invalid type: string "3", expected f64$/],
    [(r) => { r[65] = 5; }, /^measurements\[0\]: mixes rows and bare numbers/],
    [(r) => { r[130] = new Proxy(row(0), { get(t, k) { if (k === '3') throw new Error('trap'); return t[k]; } }); }, /^measurements\[0\]\[130\]: reading it threw trap$/],
    [(r) => { r[150][4] = NaN; }, /^measurements\[0\]\[150\]\[4\] \(My\) must be a finite number, got NaN$/],
    [(r) => { r[199] = [1, 2, 3, 4, 5]; }, /^measurements\[0\]\[199\]: expected 6 numbers \[Fx, Fy, Fz, Mx, My, Mz\], got 5$/],
    [(r) => { r[190][0] = [1]; }, /^measurements\[0\]\[190\]\[0\]: invalid type: sequence, expected f64$/],
  ];
  for (const [change, message] of cases) assert.match(refused(contact(change)).message, message);
});

test('rows read in bulk give the run the same rows give as one Float64Array', () => {
  const rows = contact(() => {});
  rows[10] = Float64Array.from(rows[10]);
  const a = m.runScenario({ measurements: [rows], moves: [] });
  const b = m.runScenario({ measurements: [Float64Array.from(rows.map((r) => [...r]).flat())], moves: [] });
  assert.strictEqual(a.fingerprint, b.fingerprint);
  assert.strictEqual(a.contacts[0].samples, 200);
});

test('100,000 references to one long row are refused by their count, not copied', () => {
  for (const fill of [false, true]) {
    const long = new Array(60000);
    if (fill) long.fill(1);
    long[0] = 1;
    const e = refused(Array.from({ length: 100000 }, () => long));
    assert.match(e.message, /^measurements\[0\]\[248\]: holds more than 15000000 values in all$/);
  }
});
