// What the browser tests and the browser benchmark share: the static server
// of `make run`, and Debian's Chromium driven by playwright-core.
import { after, before } from 'node:test';
import { mkdir } from 'node:fs/promises';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { root, serve } from '../../scripts/serve.mjs';

export { root, serve };

/** Where the browser tests keep their screenshots, for a person to look at. */
export const output = join(root, 'test-output');

/** Debian's Chromium, headless, with no background traffic. */
export function launch() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
}

/** A page at 1280×720 that records console errors and failed requests.
 *  It opens on the screen `screen` chosen before (the Lab unless asked:
 *  the address's `?lesson` or `?challenge` still wins); `screen: null`
 *  opens it as a newcomer would, with nothing chosen. */
export async function openApp(browser, url, { scale = 1, screen = 'lab', viewport = { width: 1280, height: 720 } } = {}) {
  const page = await browser.newPage({ viewport, deviceScaleFactor: scale });
  if (screen) await page.addInitScript((name) => localStorage.setItem('contact-ekf-screen', name), screen);
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`failed request: ${r.url()}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  return { page, problems };
}

/** The server and Chromium one test file shares, started before its tests
 *  and closed after them: `env.server`, `env.browser`. */
export function useBrowser() {
  const env = {};
  before(async () => {
    env.server = await serve();
    env.browser = await launch();
    await mkdir(output, { recursive: true });
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.close();
  });
  return env;
}

/** Wait until `n` contacts are in the log and none is being filtered. */
export async function contactsDone(page, n, timeout = 30000) {
  await page.waitForFunction(
    (n) => document.querySelectorAll('#log > li').length === n && !document.querySelector('#status-main').textContent.includes('filtering'),
    n,
    { timeout },
  );
}
