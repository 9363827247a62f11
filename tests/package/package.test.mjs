// The npm package as a person installs it: `make package` has written
// dist/contact-ekf-<version>.tgz; it is installed offline into an empty
// project, and runScenario is called from Node as an ES module, from Node as
// CommonJS, and in headless Chromium both from the package's web files and
// from a bundle esbuild makes of `import … from 'contact-ekf'`, the pages
// served under `Content-Security-Policy: script-src 'self' 'wasm-unsafe-eval'`.
//   make test-package
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launch, root, serve } from '../browser/harness.mjs';

const version = readFileSync(join(root, 'Cargo.toml'), 'utf8').match(/^version = "([^"]+)"/m)[1];
const tarball = join(root, 'dist', `contact-ekf-${version}.tgz`);
const pinned = JSON.parse(readFileSync(join(root, 'tests', 'data', 'fingerprints.json'), 'utf8'));
const seq1 = pinned.find((p) => JSON.stringify(p.config) === '{"preset":"paper-seq1"}').fingerprint;
export const CSP = "script-src 'self' 'wasm-unsafe-eval'";

let project;
before(() => {
  project = mkdtempSync(join(tmpdir(), 'contact-ekf-user-'));
  writeFileSync(join(project, 'package.json'), JSON.stringify({ name: 'a-user', version: '1.0.0', private: true }));
  execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', tarball], { cwd: project, stdio: 'pipe' });
});
after(() => rmSync(project, { recursive: true, force: true }));

/** What a script in the project prints, parsed as JSON. */
function run(file, source) {
  writeFileSync(join(project, file), source);
  return JSON.parse(execFileSync('node', [file], { cwd: project, encoding: 'utf8' }));
}

const REPORT = `const r = runScenario({ preset: 'paper-seq1' });
console.log(JSON.stringify({ identified: r.identified, contacts: r.contacts.length, fingerprint: r.fingerprint }));`;

function assertSeq1(r, how) {
  assert.equal(r.identified, true, `${how}: paper sequence 1 not identified`);
  assert.equal(r.contacts, 4, `${how}: contacts`);
  assert.equal(r.fingerprint, seq1, `${how}: not the pinned run`);
}

test('the tarball installs offline with its name, version, licence, exports and types', () => {
  const manifest = JSON.parse(readFileSync(join(project, 'node_modules', 'contact-ekf', 'package.json'), 'utf8'));
  assert.equal(manifest.name, 'contact-ekf');
  assert.equal(manifest.version, version);
  assert.equal(manifest.license, 'MIT');
  assert.equal(manifest.sideEffects, false);
  for (const key of ['node', 'browser', 'default']) assert.ok(manifest.exports['.'][key], `exports["."].${key}`);
  const installed = JSON.parse(readFileSync(join(project, 'package.json'), 'utf8'));
  assert.match(installed.dependencies['contact-ekf'], /contact-ekf-.*\.tgz$/);
});

test('Node, as an ES module: import { runScenario } from "contact-ekf"', () => {
  assertSeq1(run('esm.mjs', `import { runScenario } from 'contact-ekf';\n${REPORT}`), 'ESM');
});

test('Node, as CommonJS: require("contact-ekf")', () => {
  assertSeq1(run('cjs.cjs', `const { runScenario } = require('contact-ekf');\n${REPORT}`), 'CommonJS');
});

test('Node: import and require give the same instance, and the App with camelCase methods', () => {
  const r = run(
    'both.mjs',
    `import { createRequire } from 'node:module';
import * as esm from 'contact-ekf';
const cjs = createRequire(import.meta.url)('contact-ekf');
const app = new esm.App();
app.loadPreset('paper-seq1');
app.finishContact();
while (app.nextContact()) app.finishContact();
console.log(JSON.stringify({ same: esm.runScenario === cjs.runScenario, identified: app.state().identified }));`,
  );
  assert.deepEqual(r, { same: true, identified: true });
});

/** A page under the CSP that runs `script` and reports its result; every
 *  CSP violation, console error and page error is collected. */
async function inBrowser(browser, url) {
  const page = await browser.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.addInitScript(() => {
    window.violations = [];
    document.addEventListener('securitypolicyviolation', (e) => window.violations.push(`${e.violatedDirective}: ${e.blockedURI}`));
  });
  const response = await page.goto(url);
  assert.equal(response.headers()['content-security-policy'], CSP);
  await page.waitForFunction(() => window.result !== undefined || window.failure !== undefined);
  const { result, failure, violations } = await page.evaluate(() => ({ result: window.result, failure: window.failure, violations: window.violations }));
  await page.close();
  return { result, failure, violations, problems };
}

const PAGE = (script) => `<!doctype html><meta charset="utf-8"><title>contact-ekf</title><link rel="icon" href="data:,"><script type="module" src="${script}"></script>`;
const BROWSER_REPORT = `try {
  const r = runScenario({ preset: 'paper-seq1' });
  window.result = { identified: r.identified, contacts: r.contacts.length, fingerprint: r.fingerprint };
} catch (e) {
  window.failure = String(e && e.message);
}`;

test('the browser, under a strict CSP: init() then runScenario, from the web files and from a bundle', async () => {
  // Straight from the installed package's web target.
  writeFileSync(
    join(project, 'web.js'),
    `import init, { runScenario } from './node_modules/contact-ekf/web/contact_ekf.js';\nawait init();\n${BROWSER_REPORT}\n`,
  );
  writeFileSync(join(project, 'web.html'), PAGE('web.js'));
  // Through a bundler: esbuild resolves "contact-ekf" by the package's exports
  // (the browser condition); the .wasm is passed to init by its URL.
  writeFileSync(
    join(project, 'entry.js'),
    `import init, { runScenario } from 'contact-ekf';\nawait init({ module_or_path: new URL('./node_modules/contact-ekf/web/contact_ekf_bg.wasm', document.baseURI) });\n${BROWSER_REPORT}\n`,
  );
  execFileSync(join(root, 'node_modules', '.bin', 'esbuild'), ['entry.js', '--bundle', '--format=esm', '--platform=browser', '--outfile=bundle.js', '--log-level=warning'], { cwd: project, stdio: 'pipe' });
  assert.doesNotMatch(readFileSync(join(project, 'bundle.js'), 'utf8'), /require\(['"]fs['"]\)/, 'the bundle took the Node files');
  writeFileSync(join(project, 'bundle.html'), PAGE('bundle.js'));

  const server = await serve(0, { dir: `${project}/`, headers: { 'content-security-policy': CSP } });
  const browser = await launch();
  try {
    for (const page of ['web.html', 'bundle.html']) {
      const { result, failure, violations, problems } = await inBrowser(browser, `${server.url}${page}`);
      assert.deepEqual(violations, [], `${page}: CSP violations`);
      assert.deepEqual(problems, [], `${page}: errors`);
      assert.equal(failure, undefined, `${page}: ${failure}`);
      assertSeq1(result, page);
    }
  } finally {
    await browser.close();
    await server.close();
  }
});

test("the README's Node examples run against the installed package and print what the README shows", () => {
  const readme = readFileSync(join(root, 'README.md'), 'utf8');
  for (const name of ['paper-seq1.cjs', 'explain-sample.cjs']) {
    writeFileSync(join(project, name), readFileSync(join(root, 'examples', name)));
    const out = execFileSync('node', [name], { cwd: project, encoding: 'utf8' });
    assert.ok(readme.includes('It prints:\n\n```text\n' + out + '```'), `${name} printed what the README does not show:\n${out}`);
  }
});
