// make dist: dist/contact-ekf.html, the whole app in one file (styles,
// scripts and the .wasm inlined) that works from file:// with no network.
// The page's modules become blob: URLs at load, their imports rewritten to
// point at one another; the .wasm, base64 in the page, is compiled once and
// handed to the Monte Carlo worker. A file:// page cannot start a module
// worker, so the worker is a classic script: the package as wasm-bindgen
// builds it for its `no-modules` target (pkg-worker/, made by `make dist`
// from the same compiled .wasm), then the worker's own code.
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const read = (path) => readFile(join(root, path), 'utf8');

const [html, css, main, scene, uncertainty, worker, pkg, classicPkg, wasm] = await Promise.all([
  read('index.html'),
  read('www/style.css'),
  read('www/main.js'),
  read('www/scene.js'),
  read('www/uncertainty.js'),
  read('www/montecarlo.js'),
  read('pkg/contact_ekf.js'),
  read('pkg-worker/contact_ekf.js'),
  readFile(join(root, 'pkg/contact_ekf_bg.wasm')),
]);

function replaceOnce(text, what, by, where) {
  if (!text.includes(what)) throw new Error(`dist: ${where} no longer contains ${what}`);
  return text.replace(what, by);
}

// Inline text must not close its own element early.
const safe = (text) => text.replace(/<\/(script|style)/gi, '<\\/$1');

// The no-modules package defines one global, `wasm_bindgen`: the init
// function with the exports as its properties.
const workerScript = `${classicPkg}\nconst init = wasm_bindgen;\nconst { MonteCarlo } = wasm_bindgen;\n` +
  replaceOnce(worker, "import init, { MonteCarlo } from '../pkg/contact_ekf.js';", '', 'www/montecarlo.js');

const bootstrap = `
const sources = ${safe(JSON.stringify({ pkg, scene, uncertainty, worker: workerScript, main }))};
const blob = (code) => URL.createObjectURL(new Blob([code], { type: 'text/javascript' }));
const bytes = Uint8Array.from(atob(document.getElementById('contact-ekf-wasm').textContent), (c) => c.charCodeAt(0));
globalThis.contactEkfWasm = await WebAssembly.compile(bytes);
const pkg = blob(sources.pkg);
const scene = blob(sources.scene);
const uncertainty = blob(sources.uncertainty.replace("'./scene.js'", JSON.stringify(scene)));
const worker = blob(sources.worker);
const main = sources.main
  .replace("'../pkg/contact_ekf.js'", JSON.stringify(pkg))
  .replace("'./scene.js'", JSON.stringify(scene))
  .replace("'./uncertainty.js'", JSON.stringify(uncertainty))
  .replace("new URL('./montecarlo.js', import.meta.url)", JSON.stringify(worker))
  .replace("new Worker(WORKER_URL, { type: 'module' })", 'new Worker(WORKER_URL)');
await import(blob(main));
`;

let out = replaceOnce(html, '<link rel="stylesheet" href="www/style.css">', `<style>\n${safe(css)}</style>`, 'index.html');
out = replaceOnce(
  out,
  '<script type="module" src="www/main.js"></script>',
  `<script type="application/octet-stream" id="contact-ekf-wasm">${wasm.toString('base64')}</script>\n  <script type="module">${bootstrap}</script>`,
  'index.html',
);
for (const [what, where, text] of [
  ["'../pkg/contact_ekf.js'", 'www/main.js', main],
  ["'./scene.js'", 'www/main.js', main],
  ["'./uncertainty.js'", 'www/main.js', main],
  ["'./scene.js'", 'www/uncertainty.js', uncertainty],
  ["new URL('./montecarlo.js', import.meta.url)", 'www/main.js', main],
  ["new Worker(WORKER_URL, { type: 'module' })", 'www/main.js', main],
  ["'../pkg/contact_ekf.js'", 'www/montecarlo.js', worker],
]) {
  if (!text.includes(what)) throw new Error(`dist: ${where} no longer contains ${what}`);
}
await mkdir(join(root, 'dist'), { recursive: true });
await writeFile(join(root, 'dist', 'contact-ekf.html'), out);
console.log(`dist/contact-ekf.html: ${(out.length / 1024).toFixed(0)} KiB`);
