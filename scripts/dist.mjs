// make dist: dist/contact-ekf.html, the whole app in one file (styles,
// scripts and the .wasm inlined) that works from file:// with no network.
// esbuild bundles the page's modules, from www/main.js, into one module
// script. The .wasm, base64 in the page, is compiled once, before the page
// starts, into `globalThis.contactEkfWasm`: the page initialises with it and
// hands it to its Monte Carlo workers. A file:// page cannot start a module
// worker, so the worker is a classic script, started from the blob: URL in
// `globalThis.contactEkfWorker`: the package as wasm-bindgen builds it for its
// `no-modules` target (pkg-worker/, made by `make dist` from the same compiled
// .wasm), then www/montecarlo.js bundled, its import of the package bound to
// that script's global.
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build } from 'esbuild';

const root = fileURLToPath(new URL('..', import.meta.url));
const read = (path) => readFile(join(root, path), 'utf8');

const [html, css, classicPkg, wasm] = await Promise.all([
  read('index.html'),
  read('www/style.css'),
  read('pkg-worker/contact_ekf.js'),
  readFile(join(root, 'pkg/contact_ekf_bg.wasm')),
]);

/** One script bundled from `entry`, as text. */
async function bundle(entry, options) {
  const result = await build({ entryPoints: [join(root, entry)], bundle: true, write: false, charset: 'utf8', logLevel: 'warning', ...options });
  return result.outputFiles[0].text;
}

/** The package imported by the worker, as the no-modules script defines it:
 *  one global, `wasm_bindgen`, the init function with the exports as its
 *  properties. */
const classicPackage = {
  name: 'classic-package',
  setup(on) {
    on.onResolve({ filter: /\/pkg\/contact_ekf\.js$/ }, () => ({ path: 'wasm_bindgen', namespace: 'classic-package' }));
    on.onLoad({ filter: /.*/, namespace: 'classic-package' }, () => ({
      contents: 'export default wasm_bindgen;\nexport const { MonteCarlo } = wasm_bindgen;\n',
    }));
  },
};

const worker = await bundle('www/montecarlo.js', { format: 'iife', banner: { js: classicPkg }, plugins: [classicPackage] });

// Run before the page's modules: the .wasm compiled, the worker's URL made.
const bootstrap = `{
  const bytes = Uint8Array.from(atob(document.getElementById('contact-ekf-wasm').textContent), (c) => c.charCodeAt(0));
  globalThis.contactEkfWasm = await WebAssembly.compile(bytes);
  globalThis.contactEkfWorker = URL.createObjectURL(new Blob([${JSON.stringify(worker)}], { type: 'text/javascript' }));
}`;
const page = await bundle('www/main.js', { format: 'esm', banner: { js: bootstrap } });

function replaceOnce(text, what, by) {
  if (!text.includes(what)) throw new Error(`dist: index.html no longer contains ${what}`);
  return text.replace(what, () => by);
}

// Inline text must not close its own element early.
const safe = (text) => text.replace(/<\/(script|style)/gi, '<\\/$1');

let out = replaceOnce(html, '<link rel="stylesheet" href="www/style.css">', `<style>\n${safe(css)}</style>`);
out = replaceOnce(
  out,
  '<script type="module" src="www/main.js"></script>',
  `<script type="application/octet-stream" id="contact-ekf-wasm">${wasm.toString('base64')}</script>\n  <script type="module">${safe(page)}</script>`,
);
await mkdir(join(root, 'dist'), { recursive: true });
await writeFile(join(root, 'dist', 'contact-ekf.html'), out);
console.log(`dist/contact-ekf.html: ${(Buffer.byteLength(out) / 1024).toFixed(0)} KiB`);
