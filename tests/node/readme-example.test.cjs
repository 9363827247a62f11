// The README's Node example runs and prints the paper-seq1 result; its code
// in the README is the file itself. The examples require('contact-ekf') as
// a user's script does: here it resolves to pkg-node/ (through NODE_PATH);
// tests/package runs them against the installed tarball.
const test = require('node:test');
const assert = require('node:assert');
const { execFileSync: run } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');

const root = path.join(__dirname, '..', '..');
const example = path.join(root, 'examples', 'paper-seq1.cjs');

const modules = fs.mkdtempSync(path.join(os.tmpdir(), 'contact-ekf-modules-'));
fs.mkdirSync(path.join(modules, 'contact-ekf'));
fs.writeFileSync(path.join(modules, 'contact-ekf', 'index.js'), `module.exports = require(${JSON.stringify(path.join(root, 'pkg-node', 'contact_ekf.js'))});\n`);
test.after(() => fs.rmSync(modules, { recursive: true, force: true }));
const execFileSync = (file, args, options) => run(file, args, { ...options, env: { ...process.env, NODE_PATH: modules } });

test('the Node example prints the paper-seq1 result', () => {
  const out = execFileSync(process.execPath, [example], { encoding: 'utf8' });
  const lines = out.trim().split('\n');
  assert.match(lines[0], /^contact 1 \(first contact\): .*undetermined: alpha_deg, beta_deg, gamma_deg, y, z$/);
  assert.match(lines[1], /^contact 2 \("turn"\): .*undetermined: alpha_deg, gamma_deg$/);
  assert.match(lines[2], /^contact 3 \(\{"tilt_deg":26\}\): .*undetermined: alpha_deg, gamma_deg$/);
  assert.match(lines[3], /^contact 4 \("reverse"\): .*undetermined: none$/);
  assert.strictEqual(lines[4], 'P after contact 1, angle block: 0.0203 -0.0102 -0.0102');
  assert.strictEqual(lines[5], 'identified: true after 4 contacts');
  assert.strictEqual(lines[6], 'bad input: truth.alpha_deg must lie in (0°, 90°), got 95');
});

test('the README shows the example and what it prints, as they are', () => {
  const readme = fs.readFileSync(path.join(root, 'README.md'), 'utf8');
  const code = fs.readFileSync(example, 'utf8').trim();
  assert.ok(readme.includes(code), 'README.md does not contain examples/paper-seq1.cjs verbatim');
  const out = execFileSync(process.execPath, [example], { encoding: 'utf8' });
  assert.ok(readme.includes('It prints:\n\n```text\n' + out + '```'), 'README.md does not show what the example prints');
});

test('the README shows the explainSample example and what it prints, as they are', () => {
  const readme = fs.readFileSync(path.join(root, 'README.md'), 'utf8');
  const file = path.join(root, 'examples', 'explain-sample.cjs');
  assert.ok(readme.includes(fs.readFileSync(file, 'utf8').trim()), 'README.md does not contain examples/explain-sample.cjs verbatim');
  const out = execFileSync(process.execPath, [file], { encoding: 'utf8' });
  assert.match(out, /^contact 2, sample 37, turn sign -1\n/);
  assert.match(out, /channels that inform \(non-zero rows of H\): Fy, Fz, Mx\n/);
  assert.ok(readme.includes('It prints:\n\n```text\n' + out + '```'), 'README.md does not show what the example prints');
});
