// The npm package: stages pkg/ (wasm-bindgen's web target, ES modules with
// `init`) and pkg-node/ (its nodejs target, CommonJS) under
// target/npm/contact-ekf/ with the package's own package.json, an ES module
// entry for Node, the README and the licence, then packs it with `npm pack`
// into dist/contact-ekf-<version>.tgz. The repository's package.json (the
// test tooling, private) is not part of it.
//   make package   (builds pkg/ and pkg-node/ first)
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = fileURLToPath(new URL('..', import.meta.url));
const stage = join(root, 'target', 'npm', 'contact-ekf');
const out = join(root, 'dist');

/** The `[package]` table's `key = "value"` of Cargo.toml. */
function cargo(key) {
  const text = readFileSync(join(root, 'Cargo.toml'), 'utf8');
  const table = text.split(/^\[/m).find((t) => t.startsWith('package]'));
  const m = table && table.match(new RegExp(`^${key} = "([^"]*)"`, 'm'));
  if (!m) throw new Error(`Cargo.toml's [package] has no ${key}`);
  return m[1];
}

const version = cargo('version');
const files = ['contact_ekf.js', 'contact_ekf.d.ts', 'contact_ekf_bg.wasm', 'contact_ekf_bg.wasm.d.ts'];

rmSync(stage, { recursive: true, force: true });
for (const [from, to, type] of [['pkg', 'web', 'module'], ['pkg-node', 'node', 'commonjs']]) {
  mkdirSync(join(stage, to), { recursive: true });
  for (const f of files) copyFileSync(join(root, from, f), join(stage, to, f));
  // Each folder says how Node reads its .js files.
  writeFileSync(join(stage, to, 'package.json'), `${JSON.stringify({ type }, null, 2)}\n`);
}

// Node's ES module entry: the CommonJS package's exports, by name.
const names = Object.keys(createRequire(import.meta.url)(join(root, 'pkg-node', 'contact_ekf.js'))).sort();
writeFileSync(
  join(stage, 'node', 'contact_ekf.mjs'),
  '// The Node package as an ES module: the same instance as require() gives.\n' +
    "import { createRequire } from 'node:module';\n\n" +
    "const m = createRequire(import.meta.url)('./contact_ekf.js');\n" +
    `export const { ${names.join(', ')} } = m;\n`,
);
copyFileSync(join(stage, 'node', 'contact_ekf.d.ts'), join(stage, 'node', 'contact_ekf.d.mts'));

for (const f of ['README.md', 'LICENSE']) copyFileSync(join(root, f), join(stage, f));

const manifest = {
  name: 'contact-ekf',
  version,
  description: cargo('description'),
  license: cargo('license'),
  repository: { type: 'git', url: `git+${cargo('repository')}.git` },
  keywords: ['kalman-filter', 'ekf', 'robotics', 'force-torque', 'webassembly', 'wasm'],
  // The browser and bundlers get the web target (call `init()` first);
  // Node gets the nodejs target, ready on import or require.
  exports: {
    '.': {
      node: {
        import: { types: './node/contact_ekf.d.mts', default: './node/contact_ekf.mjs' },
        require: { types: './node/contact_ekf.d.ts', default: './node/contact_ekf.js' },
      },
      browser: { types: './web/contact_ekf.d.ts', default: './web/contact_ekf.js' },
      default: { types: './web/contact_ekf.d.ts', default: './web/contact_ekf.js' },
    },
    './web': { types: './web/contact_ekf.d.ts', default: './web/contact_ekf.js' },
    './web/contact_ekf_bg.wasm': './web/contact_ekf_bg.wasm',
    './node': {
      import: { types: './node/contact_ekf.d.mts', default: './node/contact_ekf.mjs' },
      require: { types: './node/contact_ekf.d.ts', default: './node/contact_ekf.js' },
    },
    './package.json': './package.json',
  },
  main: './node/contact_ekf.js',
  module: './web/contact_ekf.js',
  browser: './web/contact_ekf.js',
  types: './web/contact_ekf.d.ts',
  files: ['web/', 'node/', 'README.md', 'LICENSE'],
  sideEffects: false,
  engines: { node: '>=18' },
};
writeFileSync(join(stage, 'package.json'), `${JSON.stringify(manifest, null, 2)}\n`);

mkdirSync(out, { recursive: true });
const packed = JSON.parse(
  execFileSync('npm', ['pack', '--json', '--pack-destination', out], { cwd: stage, encoding: 'utf8' }),
)[0];
console.log(`package: dist/${packed.filename} (${packed.entryCount} files, ${(packed.size / 1024).toFixed(0)} KiB)`);
