// The app under a strict Content-Security-Policy, as a site that forbids
// eval serves it: `script-src 'self' 'wasm-unsafe-eval'` on every response
// (the page, its modules, the Monte Carlo worker). No violation is reported,
// no error logged, and a preset and a Monte Carlo batch in a worker run.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, serve } from './harness.mjs';

const CSP = "script-src 'self' 'wasm-unsafe-eval'";
const env = {};
before(async () => {
  env.server = await serve(0, { headers: { 'content-security-policy': CSP } });
  env.browser = await launch();
});
after(async () => {
  await env.browser?.close();
  await env.server?.close();
});

const button = (page, name) => page.getByRole('button', { name, exact: true });

async function open(path) {
  const page = await env.browser.newPage({ viewport: { width: 1280, height: 720 } });
  await page.addInitScript(() => localStorage.setItem('contact-ekf-screen', 'lab'));
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') problems.push(`worker console: ${m.text()}`); }));
  await page.addInitScript(() => {
    window.violations = [];
    document.addEventListener('securitypolicyviolation', (e) => window.violations.push(`${e.violatedDirective}: ${e.blockedURI}`));
  });
  const response = await page.goto(`${env.server.url}${path}`);
  assert.equal(response.headers()['content-security-policy'], CSP);
  return { page, problems };
}

test('the app runs a preset and a Monte Carlo batch with no CSP violation', async () => {
  const { page, problems } = await open('');
  await page.waitForSelector('body[data-ready="true"]');
  await page.locator('#speed').fill('100');
  await button(page, 'Paper sequence 1').click();
  await page.waitForFunction(() => document.querySelector('#status-main').textContent.startsWith('Identified'), null, { timeout: 30000 });
  assert.equal(await page.locator('#log > li').count(), 4);
  await page.getByRole('textbox', { name: 'Runs', exact: true }).fill('100');
  await button(page, 'Run Monte Carlo').click();
  await page.waitForFunction(() => document.getElementById('mc-status').textContent.startsWith('Done'), null, { timeout: 60000 });
  assert.match(await page.locator('#mc-status').textContent(), /^Done: 100 runs × 3 strategies/);
  assert.equal(await page.locator('#mc-table tbody tr').count(), 3);
  assert.deepEqual(await page.evaluate(() => window.violations), []);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the policy is enforced: a page that compiles code with Function reports a violation', async () => {
  // The same server and policy, on a module that does what the reader no
  // longer does: without this, the test above could not fail.
  const { page } = await open('tests/browser/csp-probe.html');
  await page.waitForFunction(() => window.probed !== undefined);
  assert.equal(await page.evaluate(() => window.probed), 'EvalError');
  assert.match((await page.evaluate(() => window.violations)).join(' '), /script-src/);
  await page.close();
});
