#!/usr/bin/env node
// Seeded, reproducible fuzzing of contact-ekf's WebAssembly package (the
// Node/CommonJS build from `wasm-pack build --target nodejs`).
//
//   node tests/fuzz/fuzz.mjs --cases 100000 --seed 1 [--pkg DIR] [--only runScenario,App]
//   node tests/fuzz/fuzz.mjs --seed 1 --case 1234        # rerun exactly one case, verbosely
//
// Every case k of seed s is a pure function of (s, k, --light): the same case
// on any package, in any order. Cases run in a worker thread; the parent
// restarts the worker (a fresh WebAssembly instance) after a trap, a poisoned
// instance or a hang. See tests/fuzz/README.md for the outcome classes.

import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { types as utilTypes } from 'node:util';
import { performance } from 'node:perf_hooks';
import fs from 'node:fs';
import path from 'node:path';

// ---------------------------------------------------------------- options

const USAGE = `usage: node tests/fuzz/fuzz.mjs [options]
  --cases N        cases 1..N (default 3000)
  --from K         start at case K (default 1)
  --seed S         seed, an integer (default 1)
  --case K         run only case K, verbosely (repeatable: --case 5 --case 9)
  --pkg DIR        the package directory (default: pkg-node at the repo root)
  --only LIST      comma-separated targets: ${'runScenario,runMonteCarlo,MonteCarlo,filterContact,parseWrenchCsv,importWrenchCsv,App,explainSample'}
  --light          no slow generators (huge arrays, huge strings, big-but-valid work)
  --heavy-rate P   share of cases drawn from the slow generators (default 1/8000)
  --timeout SEC    a case running longer is a hang (default 20)
  --slow SEC       a case running longer is listed as slow (default 2)
  --examples N     examples kept per target and class (default 5)
  --reuse-worker   after a trap, load a fresh instance in the same worker
                   instead of starting a new worker (faster when traps are many)
  --warmup N       valid cases a new worker runs (unrecorded, own seed) before it
                   takes over, so that restarts run less cold code (default 0)
  --no-rerun       do not rerun each new trap / bad result alone in a fresh worker
  --full           with --case: print the inputs whole (every array element)
  --json FILE      also write the full report as JSON
  --quiet          no progress lines`;

function parseArgs(argv) {
  const o = {
    cases: 3000, from: 1, seed: 1, caseList: [], pkg: null, only: null, light: false,
    heavyRate: 1 / 8000, timeout: 20, slow: 2, examples: 5, rerun: true, json: null, quiet: false, warmup: 0,
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`${a} needs a value`);
      return argv[++i];
    };
    const int = (s) => {
      const v = Number(s);
      if (!Number.isSafeInteger(v)) throw new Error(`${a}: expected an integer, got ${s}`);
      return v;
    };
    switch (a) {
      case '--cases': o.cases = int(next()); break;
      case '--from': o.from = int(next()); break;
      case '--seed': o.seed = int(next()); break;
      case '--case': o.caseList.push(int(next())); break;
      case '--pkg': o.pkg = next(); break;
      case '--only': o.only = next().split(',').map((s) => s.trim()).filter(Boolean); break;
      case '--light': o.light = true; break;
      case '--heavy-rate': o.heavyRate = Number(next()); break;
      case '--timeout': o.timeout = Number(next()); break;
      case '--slow': o.slow = Number(next()); break;
      case '--examples': o.examples = int(next()); break;
      case '--no-rerun': o.rerun = false; break;
      case '--json': o.json = next(); break;
      case '--quiet': o.quiet = true; break;
      case '--full': o.full = true; break;
      case '--reuse-worker': o.reuseWorker = true; break;
      case '--warmup': o.warmup = int(next()); break;
      case '-h': case '--help': console.log(USAGE); process.exit(0); break;
      default: throw new Error(`unknown option ${a}\n${USAGE}`);
    }
  }
  o.pkg = path.resolve(o.pkg ?? fileURLToPath(new URL('../../pkg-node/', import.meta.url)));
  if (o.only) {
    for (const t of o.only) if (!TARGET_NAMES.includes(t)) throw new Error(`--only: unknown target ${t}; expected ${TARGET_NAMES.join(', ')}`);
  }
  return o;
}

// ---------------------------------------------------------------- PRNG

// splitmix32 seeds xoshiro128**; one generator per case from (seed, k).
function splitmix32(a) {
  return () => {
    a = (a + 0x9e3779b9) | 0;
    let t = a ^ (a >>> 16);
    t = Math.imul(t, 0x21f0aaad);
    t ^= t >>> 15;
    t = Math.imul(t, 0x735a2d97);
    return (t ^ (t >>> 15)) >>> 0;
  };
}

class Rng {
  constructor(seed, k, salt = 0) {
    const hi = Math.floor(seed / 2 ** 32) | 0;
    const sm = splitmix32((seed | 0) ^ Math.imul(hi, 0x27d4eb2f) ^ Math.imul(k | 0, 0x85ebca77) ^ Math.imul(Math.floor(k / 2 ** 32) | 0, 0xc2b2ae3d) ^ Math.imul(salt, 0x165667b1));
    for (let i = 0; i < 3; i++) sm();
    this.s = new Uint32Array([sm(), sm(), sm(), sm()]);
    if (!(this.s[0] | this.s[1] | this.s[2] | this.s[3])) this.s[0] = 1;
  }
  u32() {
    const s = this.s;
    const rotl = (x, k) => (x << k) | (x >>> (32 - k));
    const result = Math.imul(rotl(Math.imul(s[1], 5), 7), 9) >>> 0;
    const t = s[1] << 9;
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3];
    s[2] ^= t; s[3] = rotl(s[3], 11);
    return result;
  }
  float() { return ((this.u32() >>> 5) * 67108864 + (this.u32() >>> 6)) / 9007199254740992; }
  range(a, b) { return a + (b - a) * this.float(); }
  int(a, b) { return a + Math.floor(this.float() * (b - a + 1)); }
  chance(p) { return this.float() < p; }
  pick(arr) { return arr[Math.floor(this.float() * arr.length)]; }
  normal() {
    const u = 1 - this.float(), v = this.float();
    return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v);
  }
  // weighted([[w, x], ...]) → x; a function x is called with the rng
  weighted(list) {
    let total = 0;
    for (const [w] of list) total += w;
    let u = this.float() * total;
    for (const [w, x] of list) {
      if ((u -= w) < 0) return typeof x === 'function' ? x(this) : x;
    }
    const x = list[list.length - 1][1];
    return typeof x === 'function' ? x(this) : x;
  }
  shuffle(arr) {
    for (let i = arr.length - 1; i > 0; i--) {
      const j = Math.floor(this.float() * (i + 1));
      [arr[i], arr[j]] = [arr[j], arr[i]];
    }
    return arr;
  }
  sample(arr, n) { return this.shuffle(arr.slice()).slice(0, n); }
}

// ---------------------------------------------------------------- describing inputs

// Generated values that must not be walked (proxies, getters, huge things)
// carry a description here; describe() prints it instead of touching them.
const TAG = new WeakMap();
function tag(value, desc) {
  if ((typeof value === 'object' && value !== null) || typeof value === 'function') TAG.set(value, desc);
  return value;
}

// Values our hostile inputs throw: seeing one come back unchanged means the
// exception unwound through the WebAssembly frames.
const THROWN_OBJECTS = new WeakSet();
const THROWN_PRIMITIVES = new Set(['FUZZ-HOSTILE string', 0xf0220, Symbol.for('FUZZ-HOSTILE')]);
function hostileThrow(what, how = 'Error') {
  let v;
  switch (how) {
    case 'string': v = 'FUZZ-HOSTILE string'; break;
    case 'number': v = 0xf0220; break;
    case 'symbol': v = Symbol.for('FUZZ-HOSTILE'); break;
    case 'object': v = { fuzzHostile: what }; THROWN_OBJECTS.add(v); break;
    case 'TypeError': v = new TypeError(`FUZZ-HOSTILE ${what}`); THROWN_OBJECTS.add(v); break;
    default: v = new Error(`FUZZ-HOSTILE ${what}`); THROWN_OBJECTS.add(v); break;
  }
  throw v;
}
function isOurThrow(e) {
  return (typeof e === 'object' && e !== null) ? THROWN_OBJECTS.has(e) : THROWN_PRIMITIVES.has(e);
}

// --full (with --case): print arrays and strings whole
const DESCRIBE = { full: false };

function describe(v, depth = 0, seen = new Set(), budget = { n: DESCRIBE.full ? 5e7 : 700 }) {
  // A hostile value may throw while it is being described (a Proxy of a Map, say).
  let out;
  try {
    out = describeInner(v, depth, seen, budget);
  } catch {
    out = '<a value that throws when described>';
  }
  budget.n -= out.length;
  return out;
}
function describeInner(v, depth, seen, budget) {
  if (budget.n <= 0) return '…';
  switch (typeof v) {
    case 'number': return Object.is(v, -0) ? '-0' : String(v);
    case 'bigint': return `${v}n`;
    case 'string': return v.length > (DESCRIBE.full ? 1e6 : 80) ? `${JSON.stringify(v.slice(0, 40))}…(length ${v.length})` : JSON.stringify(v);
    case 'symbol': return String(v);
    case 'undefined': return 'undefined';
    case 'boolean': return String(v);
    case 'function': return TAG.has(v) ? `<${TAG.get(v)}>` : `<function ${v.name || 'anonymous'}>`;
    default: break;
  }
  if (v === null) return 'null';
  if (TAG.has(v)) return `<${TAG.get(v)}>`;
  if (utilTypes.isProxy(v)) return '<Proxy>';
  if (seen.has(v)) return '<cycle>';
  if (depth > 7) return '…';
  seen.add(v);
  try {
    if (ArrayBuffer.isView(v) && !(v instanceof DataView)) {
      const name = v.constructor?.name ?? 'TypedArray';
      const items = [];
      const n = Math.min(v.length, DESCRIBE.full ? 1e6 : 8);
      for (let i = 0; i < n; i++) items.push(typeof v[i] === 'bigint' ? `${v[i]}n` : describeInner(v[i], depth + 1, seen, budget));
      return `${name}(${v.length})[${items.join(', ')}${v.length > n ? ', …' : ''}]`;
    }
    if (v instanceof DataView) return `DataView(${v.byteLength})`;
    if (v instanceof ArrayBuffer) return `ArrayBuffer(${v.byteLength})`;
    if (typeof SharedArrayBuffer !== 'undefined' && v instanceof SharedArrayBuffer) return `SharedArrayBuffer(${v.byteLength})`;
    if (Array.isArray(v)) {
      const n = DESCRIBE.full ? Math.min(v.length, 1e6) : Math.min(v.length, v.length > 24 ? 8 : 24);
      const items = [];
      for (let i = 0; i < n && budget.n > 0; i++) {
        items.push(i in v ? describe(v[i], depth + 1, seen, budget) : '<hole>');
      }
      const extra = Object.keys(v).filter((k) => !/^\d+$/.test(k));
      const more = extra.length ? `, ${extra.slice(0, 3).map((k) => `${k}: ${describe(v[k], depth + 1, seen, budget)}`).join(', ')}` : '';
      return `[${items.join(', ')}${v.length > n ? `, …(length ${v.length})` : ''}${more}]`;
    }
    if (v instanceof Date) return 'Date';
    if (v instanceof Map) return `Map(${v.size})`;
    if (v instanceof Set) return `Set(${v.size})`;
    if (v instanceof RegExp) return String(v);
    if (v instanceof Error) return `${v.name}(${JSON.stringify(v.message)})`;
    if (v instanceof Promise) return 'Promise';
    if (v instanceof WeakMap) return 'WeakMap';
    if (v instanceof Number || v instanceof String || v instanceof Boolean) return `new ${v.constructor.name}(${describe(v.valueOf())})`;
    const proto = Object.getPrototypeOf(v);
    const prefix = proto === null ? 'Object.create(null) ' : proto === Object.prototype ? '' : `<${proto.constructor?.name ?? 'proto'}> `;
    const keys = Reflect.ownKeys(v);
    const parts = [];
    for (const k of keys.slice(0, 24)) {
      if (budget.n <= 0) { parts.push('…'); break; }
      const d = Object.getOwnPropertyDescriptor(v, k);
      const name = typeof k === 'symbol' ? `[${String(k)}]` : /^[A-Za-z_$][\w$]*$/.test(k) ? k : JSON.stringify(k);
      const val = d.get || d.set ? '<getter>' : describe(d.value, depth + 1, seen, budget);
      parts.push(`${name}: ${val}`);
    }
    if (keys.length > 24) parts.push(`…(${keys.length} keys)`);
    return `${prefix}{${parts.join(', ')}}`;
  } finally {
    seen.delete(v);
  }
}

function describeSteps(steps, upto = steps.length) {
  return steps.slice(0, upto).map((s) => s.describe?.() ?? `${s.label}(${(s.args ?? []).map((a) => describe(a)).join(', ')})`).join('; ');
}

// ---------------------------------------------------------------- checks

function jacobiEigenvalues(m) {
  const n = m.length;
  const a = m.map((row) => row.slice());
  let scale = 0;
  for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) scale += a[i][j] * a[i][j];
  if (scale === 0) return new Array(n).fill(0);
  for (let sweep = 0; sweep < 100; sweep++) {
    let off = 0;
    for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) off += a[i][j] * a[i][j];
    if (off <= 1e-32 * scale) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        const apq = a[p][q];
        if (apq === 0) continue;
        const theta = (a[q][q] - a[p][p]) / (2 * apq);
        const t = Math.abs(theta) > 1e150 ? 1 / (2 * theta) : Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (let k = 0; k < n; k++) {
          const apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  return a.map((row, i) => row[i]).sort((x, y) => x - y);
}

// null if P (n×n rows) is a covariance: finite, symmetric within 1e-9
// relative, PSD after scaling by its diagonal (smallest eigenvalue ≥ -1e-9).
function covarianceProblem(P) {
  const n = P.length;
  for (let i = 0; i < n; i++) {
    if (!Array.isArray(P[i]) && !ArrayBuffer.isView(P[i])) return 'covariance: not a matrix';
    if (P[i].length !== n) return `covariance: row ${i} has ${P[i].length} entries, expected ${n}`;
    for (let j = 0; j < n; j++) if (typeof P[i][j] !== 'number' || !Number.isFinite(P[i][j])) return 'covariance: non-finite entry';
  }
  const d = [];
  for (let i = 0; i < n; i++) {
    if (P[i][i] < 0) return 'covariance: negative variance on the diagonal';
    d.push(P[i][i] > 0 ? Math.sqrt(P[i][i]) : 1);
  }
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      const s = Math.max(Math.abs(P[i][j]), Math.abs(P[j][i]), d[i] * d[j] * (P[i][i] > 0 && P[j][j] > 0 ? 1 : 0));
      if (Math.abs(P[i][j] - P[j][i]) > 1e-9 * s) return 'covariance: not symmetric (1e-9 relative)';
    }
  }
  const c = [];
  for (let i = 0; i < n; i++) {
    c.push([]);
    for (let j = 0; j < n; j++) c[i].push((P[i][j] + P[j][i]) / 2 / (d[i] * d[j]));
  }
  if (c.some((row) => row.some((x) => !Number.isFinite(x)))) return 'covariance: scaling overflows';
  const ev = jacobiEigenvalues(c);
  if (ev[0] < -1e-9) return `covariance: not positive semi-definite (scaled min eigenvalue ${ev[0].toPrecision(3)})`;
  return null;
}

function rowsOf(flat, n, offset = 0) {
  const rows = [];
  for (let i = 0; i < n; i++) rows.push(Array.from(flat.slice(offset + i * n, offset + (i + 1) * n)));
  return rows;
}

// Walk a returned value: every number finite, every `covariance` a covariance.
function resultProblem(value) {
  const problems = [];
  const seen = new Set();
  let nodes = 0;
  const walk = (v, p, depth) => {
    if (problems.length) return;
    if (typeof v === 'number') {
      if (!Number.isFinite(v)) problems.push(`non-finite number (${v}) at ${p || 'result'}`);
      return;
    }
    if (typeof v !== 'object' || v === null) return;
    if (seen.has(v) || depth > 64 || ++nodes > 2e6) return;
    seen.add(v);
    if (ArrayBuffer.isView(v) && !(v instanceof DataView)) {
      for (let i = 0; i < v.length; i++) if (typeof v[i] === 'number' && !Number.isFinite(v[i])) { problems.push(`non-finite number (${v[i]}) at ${p}[]`); return; }
      return;
    }
    if (Array.isArray(v)) {
      for (let i = 0; i < v.length; i++) walk(v[i], `${p}[]`, depth + 1);
      return;
    }
    for (const k of Object.keys(v)) {
      const sub = p ? `${p}.${k}` : k;
      if (k === 'covariance' && Array.isArray(v[k])) {
        const why = covarianceProblem(v[k]);
        if (why) { problems.push(`${why} at ${sub}`); return; }
      }
      walk(v[k], sub, depth + 1);
    }
  };
  walk(value, '', 0);
  return problems[0] ?? null;
}

const STATUSES = ['identified', 'undetermined', 'inconsistent', 'diverged'];
/** A run called identified must be sound: its status says so, its last
 *  estimate lies in the physical ranges, and its NIS is not orders of
 *  magnitude past its band (issue class N4). */
function identifiedProblem(v) {
  if (!STATUSES.includes(v.status)) return `runScenario: status ${describe(v.status)}`;
  if (v.identified !== (v.status === 'identified')) return `runScenario: identified ${v.identified} with status ${v.status}`;
  if (!v.identified) return null;
  const e = v.contacts[v.contacts.length - 1].estimate;
  if (!(e.force > 0) || [e.alpha_deg, e.beta_deg, e.gamma_deg].some((a) => !(Math.abs(a) <= 180)) || [e.y, e.z].some((o) => !(Math.abs(o) <= 10))) {
    return `runScenario: identified with an estimate outside the physical ranges (${describe(e).slice(0, 120)})`;
  }
  const nis = v.consistency?.nis?.value;
  if (!(nis <= 300)) return `runScenario: identified with a mean NIS of ${nis}`;
  return null;
}

const CHECKS = {
  any: (v) => resultProblem(v),
  scenario: (v) => {
    if (typeof v !== 'object' || v === null || !Array.isArray(v.contacts)) return 'runScenario result has no contacts array';
    if (v.contacts.length === 0) return 'runScenario result has no contacts';
    for (const c of v.contacts) if (!Array.isArray(c?.covariance)) return 'a contact has no covariance';
    return resultProblem(v) ?? identifiedProblem(v);
  },
  // importWrenchCsv: the readings in SI, as the generated log holds them
  // in its own units (to rounding), and a sample period that is a number.
  import: (v, step) => {
    if (typeof v !== 'object' || v === null || !Array.isArray(v.measurements) || !Array.isArray(v.columns)) return 'importWrenchCsv returned no measurements and columns';
    const why = CHECKS.csv(v.measurements, {});
    if (why) return why.replaceAll('parseWrenchCsv', 'importWrenchCsv');
    if (v.sample_period_s !== null && !(v.sample_period_s > 0)) return `importWrenchCsv: sample_period_s ${v.sample_period_s}`;
    const e = step.expected;
    if (!e) return null;
    if (e.length !== v.measurements.length) return `importWrenchCsv: ${v.measurements.length} contacts, the log holds ${e.length}`;
    for (let i = 0; i < e.length; i++) {
      if (e[i].length !== v.measurements[i].length) return `importWrenchCsv: contact ${i + 1} has ${v.measurements[i].length} rows, the log holds ${e[i].length}`;
      for (let j = 0; j < e[i].length; j++) {
        for (let c = 0; c < 6; c++) {
          const [a, b] = [v.measurements[i][j][c], e[i][j][c]];
          if (Math.abs(a - b) > 1e-9 * Math.max(1, Math.abs(b)) + (step.quantum ?? 0)) return `importWrenchCsv: contact ${i + 1} row ${j + 1} column ${c}: ${a} N or N·m, the log holds ${b}`;
        }
      }
    }
    return null;
  },
  filter: (v, step) => {
    if (!(v instanceof Float64Array) && !Array.isArray(v)) return `filterContact returned ${describe(v).slice(0, 40)}, expected a Float64Array`;
    if (v.length !== 42) return `filterContact returned ${v.length} numbers, expected 42`;
    for (let i = 0; i < 42; i++) if (!Number.isFinite(v[i])) return `filterContact: non-finite output (${v[i]}) at ${i < 6 ? `x[${i}]` : `P[${Math.floor((i - 6) / 6)}][${(i - 6) % 6}]`}`;
    const why = covarianceProblem(rowsOf(v, 6, 6));
    if (!why) return null;
    return step.priorOk === false ? `${why} (prior P not a covariance either)` : why;
  },
  csv: (v, step) => {
    if (!Array.isArray(v)) return 'parseWrenchCsv did not return an array';
    for (const c of v) {
      if (!Array.isArray(c)) return 'parseWrenchCsv: a contact is not an array';
      for (const row of c) if (!Array.isArray(row) || row.length !== 6) return 'parseWrenchCsv: a row is not 6 numbers';
    }
    const why = resultProblem(v);
    if (why) return why;
    if (step.expected) {
      const e = step.expected;
      if (e.length !== v.length) return `parseWrenchCsv: ${v.length} contacts, the file holds ${e.length}`;
      for (let i = 0; i < e.length; i++) {
        if (e[i].length !== v[i].length) return `parseWrenchCsv: contact ${i + 1} has ${v[i].length} rows, the file holds ${e[i].length}`;
        for (let j = 0; j < e[i].length; j++) {
          for (let c = 0; c < 6; c++) {
            if (!Object.is(e[i][j][c], v[i][j][c]) && !(e[i][j][c] === 0 && v[i][j][c] === 0)) return `parseWrenchCsv: contact ${i + 1} row ${j + 1} column ${c}: ${v[i][j][c]}, the file holds ${e[i][j][c]}`;
          }
        }
      }
    }
    return null;
  },
};

// ---------------------------------------------------------------- outcomes

const CLASSES = ['result', 'error', 'trap', 'hang', 'bad'];
const CLASS_LABEL = { result: 'result', error: 'error', trap: 'trap', hang: 'hang', bad: 'bad result' };
const TRAP_WORDS = /unreachable|memory access out of bounds|recursive use of an object detected/i;

function messageOf(e) {
  try {
    if (e instanceof Error) return `${e.name}: ${e.message}`;
    if (typeof e === 'symbol') return `thrown ${String(e)}`;
    return `thrown ${describe(e)}`;
  } catch {
    return '<unprintable>';
  }
}

function classifyThrow(e) {
  const message = messageOf(e);
  if (e instanceof WebAssembly.RuntimeError) return { cls: 'trap', message };
  if (TRAP_WORDS.test(message)) return { cls: 'trap', message };
  if (isOurThrow(e)) return { cls: 'error', message, note: 'the exception a hostile input threw came back unchanged (not an Error naming the input)' };
  if (e instanceof Error) {
    if (/Maximum call stack size exceeded/.test(message)) return { cls: 'error', message, note: 'JS stack overflow inside a call' };
    return { cls: 'error', message };
  }
  return { cls: 'bad', message, note: 'threw a value that is not an Error' };
}

// Fold numbers and quoted text out of a message, so that kinds group.
function normalise(message) {
  return String(message)
    .replace(/FUZZ-HOSTILE [\w ]+/g, 'FUZZ-HOSTILE …')
    .replace(/"[^"]{0,200}"|`[^`]{0,200}`|'[^']{0,200}'/g, '"…"')
    .replace(/-?\d+(\.\d+)?(e[+-]?\d+)?/gi, '#')
    .replace(/\s+/g, ' ')
    .slice(0, 160);
}

// ---------------------------------------------------------------- value pools

const EXTREMES = [0, -0, 1e-308, 5e-324, 1e308, -1e308, NaN, Infinity, -Infinity, 2 ** 32 + 200, 2 ** 53, 2 ** 53 + 2, -1, 2 ** 31, -(2 ** 31), 2 ** 64, 1e-9, 0.5, 1.5, 1e300];
const KEYS6 = ['force', 'alpha_deg', 'beta_deg', 'gamma_deg', 'y', 'z'];
const PRESETS = ['paper-seq1', 'paper-seq2', 'experiment'];
const STRATEGIES = ['random', 'greedy', 'eigen', 'scripted'];
const FILTERS = ['ekf', 'iekf', 'ukf', 'batch'];
const CHANNELS = ['Fx', 'Fy', 'Fz', 'Mx', 'My', 'Mz'];

function extreme(r) { return r.pick(EXTREMES); }

function weirdString(r) {
  return r.weighted([
    [3, () => r.pick(['', ' ', 'NaN', 'Infinity', '-Infinity', '1e308', '1e400', '5', '-1', '0', '0x10', '1_000', 'true', 'null', '[object Object]'])],
    [2, () => r.pick(['turn', 'tilt', 'reverse', 'random', 'greedy', 'eigen', 'scripted', 'joseph', 'standard', 'paper-seq1', 'PAPER-SEQ1', ' paper-seq1', 'paper-seq1\u0000', 'experiment '])],
    [1, () => r.pick(['\u0000', '\uD800', '\uDC00x', '🦀🦀', 'Δα', '\u202E', 'a\r\nb', '\uFEFF'])],
    [0.3, () => 'x'.repeat(r.pick([1000, 65536, 1e6]))],
    [0.3, () => '\u00e9'.repeat(r.pick([100, 1e5]))],
  ]);
}

function weirdValue(r, depth = 0) {
  return r.weighted([
    [5, () => extreme(r)],
    [3, () => weirdString(r)],
    [3, () => r.pick([null, undefined, true, false])],
    [2, () => r.pick([[], {}, [[]], [{}], [1, 2, 3], { length: 3 }, { 0: 1, 1: 2, length: 2 }])],
    [1, () => r.pick([Symbol('fuzz'), 5n, 2n ** 70n, -1n])],
    [1, () => tag(() => 1, 'function () => 1')],
    [1, () => r.pick([new Date(0), new Map([[1, 2]]), new Set([1]), /re/g, new Uint8Array(3), new Float64Array(6), new ArrayBuffer(8), Object.create(null), new Number(5), new String('turn'), new Boolean(false), new Error('an error'), Promise.resolve(1)])],
    [depth < 1 ? 1 : 0, () => hostile(r, {})],
  ]);
}

// Hostile JS values. `base` is a plain object to wrap (a config or part of one).
function hostile(r, base = {}, { allowSlow = true, cheap = false } = {}) {
  const keys = Object.keys(base);
  const key = keys.length ? r.pick(keys) : 'preset';
  const how = r.weighted([[8, 'Error'], [1, 'TypeError'], [1, 'string'], [0.5, 'number'], [0.5, 'symbol'], [0.5, 'object']]);
  return r.weighted([
    [4, () => {
      const o = { ...base };
      Object.defineProperty(o, key, { enumerable: true, configurable: true, get() { hostileThrow(`getter ${key}`, how); } });
      return tag(o, `object with a getter ${key} that throws ${how}, other keys ${JSON.stringify(keys.filter((k) => k !== key))}`);
    }],
    [4, () => {
      const trap = r.pick(['get', 'ownKeys', 'getOwnPropertyDescriptor', 'has', 'getPrototypeOf', 'isExtensible']);
      return tag(new Proxy({ ...base }, { [trap]() { hostileThrow(`proxy ${trap} trap`, how); } }), `Proxy(${describe(base)}) whose ${trap} trap throws ${how}`);
    }],
    [1, () => {
      let n = 0;
      const limit = r.int(1, 4);
      return tag(new Proxy({ ...base }, { get(t, p, rcv) { if (++n > limit) hostileThrow('proxy get (late)', how); return Reflect.get(t, p, rcv); } }), `Proxy(${describe(base)}) whose get trap throws from its ${limit + 1}th call`);
    }],
    [1, () => tag(new Proxy({ ...base }, { ownKeys: (t) => [...Reflect.ownKeys(t), 'ghost'] }), `Proxy(${describe(base)}) whose ownKeys adds "ghost"`)],
    [1, () => tag(new Proxy({ ...base }, {}), `transparent Proxy(${describe(base)})`)],
    [2, () => {
      const ctor = r.pick([Uint8Array, Float64Array, Array]);
      const t = ctor === Array ? [1, 2, 3] : new ctor(6);
      return tag(new Proxy(t, {}), `Proxy(new ${ctor.name}(…))`);
    }],
    [2, () => {
      const { proxy, revoke } = Proxy.revocable({ ...base }, {});
      revoke();
      return tag(proxy, 'revoked Proxy');
    }],
    [2, () => {
      const o = { ...base };
      o[r.pick(['truth', 'initial', key, 'self'])] = o;
      return tag(o, `cyclic object ${JSON.stringify(keys)} with a key pointing at itself`);
    }],
    [cheap ? 0 : 2, () => {
      const depth = r.pick([500, 1000, 3000, 5000]);
      const arrays = r.chance(0.5);
      let v = arrays ? [] : {};
      for (let i = 0; i < depth; i++) v = arrays ? [v] : { a: v };
      const o = { ...base, [r.pick(['truth', 'bogus', 'measurements', 'moves', key])]: v };
      return tag(o, `${describe(base)} with one key ${arrays ? 'arrays' : 'objects'} nested ${depth} deep`);
    }],
    [1, () => tag({ ...base, [key]: r.pick([5n, Symbol('s'), 2n ** 64n]) }, `${describe(base)} with ${key} a BigInt or Symbol`)],
    [1, () => {
      const o = { ...base, [Symbol('sym')]: 1 };
      return tag(o, `${describe(base)} plus a Symbol key`);
    }],
    [1, () => tag(Object.assign(Object.create({ ...base }), {}), `object inheriting ${describe(base)} from its prototype`)],
    [1, () => tag(Object.assign(Object.create(null), base), `Object.create(null) with ${describe(base)}`)],
    [1, () => {
      const o = () => 1;
      for (const k of keys) Object.defineProperty(o, k, { value: base[k], enumerable: true, configurable: true, writable: true });
      return tag(o, `function with the keys ${JSON.stringify(keys)}`);
    }],
    [1, () => tag({ ...base, toJSON() { hostileThrow('toJSON', how); }, valueOf() { hostileThrow('valueOf', how); }, toString() { hostileThrow('toString', how); } }, `${describe(base)} with throwing toJSON/valueOf/toString`)],
    [1, () => {
      const a = Object.values(base);
      a[Symbol.iterator] = function* () { hostileThrow('iterator', how); };
      return tag(a, 'array with a throwing Symbol.iterator');
    }],
    [1, () => {
      const it = { *[Symbol.iterator]() { yield 1; yield 2; } , length: 2 };
      return tag(it, 'iterable non-array object');
    }],
    [1, () => { const length = r.pick([2 ** 28, 2 ** 32 - 1, 2 ** 32 + 1, -1, NaN, '6', 1e308]); return tag({ length }, `array-like {length: ${describe(length)}}`); }],
    [cheap ? 0 : 1, () => {
      const a = [];
      a[r.pick([1e5, 1e6])] = 1;
      return tag({ ...base, [r.pick(['bogus', 'measurements', 'moves', 'noise_sigma'])]: a }, `${describe(base)} with a sparse array of length ~${a.length}`);
    }],
    [1, () => {
      let n = 0;
      const o = { ...base };
      Object.defineProperty(o, key, { enumerable: true, get() { return n++ % 2 ? 'changed' : base[key]; } });
      return tag(o, `object whose getter ${key} alternates between its value and "changed"`);
    }],
    [allowSlow && !GEN.light ? 0.05 : 0, () => tag({ ...base, bogus: new Array(7e7) }, `${describe(base)} plus bogus: new Array(7e7)`)],
  ]);
}

// A deep copy of plain JSON-ish data (configs before hostile wrapping).
function clone(v) {
  if (utilTypes.isProxy(v) || TAG.has(v)) return v;
  if (Array.isArray(v)) return v.map(clone);
  if (v && typeof v === 'object' && Object.getPrototypeOf(v) === Object.prototype) {
    const o = {};
    for (const k of Object.keys(v)) o[k] = clone(v[k]);
    return o;
  }
  return v;
}

const isPlainObject = (v) => v !== null && typeof v === 'object' && !TAG.has(v) && !utilTypes.isProxy(v) && Object.getPrototypeOf(v) === Object.prototype;
const isArr = (v) => !utilTypes.isProxy(v) && Array.isArray(v);

function typo(r, key) {
  const k = String(key);
  return r.weighted([
    [1, () => k.toUpperCase()],
    [1, () => k.slice(0, -1) || 'x'],
    [1, () => `${k}s`],
    [1, () => k.replace(/_(\w)/g, (_, c) => c.toUpperCase())],
    [1, () => ` ${k}`],
    [1, () => k.replace(/_deg$/, '')],
    [1, () => `${k}\u0000`],
  ]);
}

// One random mutation of plain data; returns the new root. `protect` lists
// keys whose deletion would make the case expensive (runs).
function mutateOnce(r, root, { protect = [], valid = () => ({}) } = {}) {
  const slots = [{ parent: null, key: null, v: root }];
  (function visit(v, depth) {
    if (depth > 5 || utilTypes.isProxy(v) || TAG.has(v)) return;
    if (isArr(v)) v.forEach((x, i) => { slots.push({ parent: v, key: i, v: x }); visit(x, depth + 1); });
    else if (isPlainObject(v)) for (const k of Object.keys(v)) { slots.push({ parent: v, key: k, v: v[k] }); visit(v[k], depth + 1); }
  })(root, 0);
  const s = r.pick(slots);
  const set = (nv) => {
    if (s.parent === null) root = nv;
    else s.parent[s.key] = nv;
  };
  const op = r.weighted([[3, 'delete'], [2, 'rename'], [2, 'add'], [4, 'weird'], [4, 'extreme'], [3, 'retype'], [2, 'extra'], [1, 'truncate'], [1, 'empty'], [1, 'hostile'], [1, 'swap']]);
  const v = s.v;
  switch (op) {
    case 'delete':
      if (s.parent === null) root = r.pick([undefined, null, {}]);
      else if (protect.includes(s.key)) set(extreme(r));
      else if (isArr(s.parent)) s.parent.splice(s.key, 1);
      else delete s.parent[s.key];
      break;
    case 'rename':
      if (s.parent && !isArr(s.parent)) {
        const nk = typo(r, s.key);
        if (!protect.includes(s.key)) delete s.parent[s.key];
        s.parent[nk] = v;
      } else set(weirdValue(r));
      break;
    case 'add':
      if (isPlainObject(v)) v[r.pick(['bogus', 'Preset', '__proto__', 'constructor', 'truth', 'runs', '', '0', 'x'.repeat(300)])] = weirdValue(r);
      else if (isArr(v)) v.push(weirdValue(r));
      else set(weirdValue(r));
      break;
    case 'weird': set(weirdValue(r)); break;
    case 'extreme': set(extreme(r)); break;
    case 'retype':
      if (typeof v === 'number') set(r.pick([String(v), [v], { value: v }, v !== 0, BigInt(Math.trunc(Number.isFinite(v) ? Math.min(Math.abs(v), 1e15) : 0))]));
      else if (typeof v === 'string') set(r.pick([Number(v.length), [v], { [v]: true }, v.toUpperCase(), `${v} `, new String(v)]));
      else if (typeof v === 'boolean') set(r.pick([String(v), Number(v), null]));
      else if (isPlainObject(v)) set(r.chance(0.7) ? Object.values(v) : Object.entries(v));
      else if (isArr(v)) set(r.chance(0.6) ? { ...v } : new Float64Array(v.filter((x) => typeof x === 'number')));
      else set(weirdValue(r));
      break;
    case 'extra':
      if (isArr(v)) v.push(...r.pick([['junk', {}], [0.01], [NaN], [[]], [undefined]]));
      else set([v, 'junk', {}]);
      break;
    case 'truncate':
      if (isArr(v)) set(v.slice(0, r.int(0, Math.max(0, v.length - 1))));
      else if (typeof v === 'string') set(v.slice(0, r.int(0, v.length)));
      else set(undefined);
      break;
    case 'empty': set(r.pick([[], {}, '', null])); break;
    case 'hostile': set(hostile(r, isPlainObject(v) ? v : {}, { allowSlow: false })); break;
    case 'swap': {
      const other = valid(r);
      const keys = Object.keys(other);
      if (keys.length) set(other[r.pick(keys)]);
      else set(weirdValue(r));
      break;
    }
    default: break;
  }
  return root;
}

function mutate(r, root, opts, n = r.int(1, 3)) {
  let v = clone(root);
  for (let i = 0; i < n; i++) v = mutateOnce(r, v, opts);
  return v;
}

// ---------------------------------------------------------------- the model

const DEG = Math.PI / 180;
const DEFAULT_X = [5, 38 * DEG, 7 * DEG, 3 * DEG, 0.0093, 0.0074];

function wrench(x, s, g) {
  const [F, a, b, c, y, z] = x;
  const th = a + b + c;
  return [0, -s * F * Math.cos(th), -F * Math.sin(th), s * F * (Math.cos(th) * (g.l + z) - Math.sin(th) * (g.r - y)), 0, 0];
}

function modelSamples(r, n, { x = DEFAULT_X, s = 1, g = { r: 0.0125, l: 0.1285 }, sf = 0.2, sm = 0.01 } = {}) {
  const rows = [];
  const w = wrench(x, s, g);
  for (let i = 0; i < n; i++) rows.push(w.map((v, c) => v + (c < 3 ? sf : sm) * r.normal()));
  return rows;
}

function randomTruthX(r) {
  return [r.range(3, 7), r.range(25, 55) * DEG, r.range(-10, 10) * DEG, r.range(-10, 10) * DEG, r.range(-0.01, 0.01), r.range(-0.01, 0.01)];
}

// Measurements for `k` contacts with the moves between them (turn, reverse only).
function recordedData(r, k, n) {
  const x = randomTruthX(r);
  let s = 1;
  const measurements = [];
  const moves = [];
  for (let i = 0; i < k; i++) {
    if (i > 0) {
      const m = r.pick(['turn', 'reverse', ['turn', 'reverse']]);
      moves.push(m);
      const ms = Array.isArray(m) ? m : [m];
      if (ms.includes('turn')) { s = -s; x[2] = -x[2]; x[4] = -x[4]; }
      if (ms.includes('reverse')) x[3] = -x[3];
    }
    measurements.push(modelSamples(r, n, { x, s }).map((row) => row.map((v) => +v.toPrecision(r.int(4, 17)))));
  }
  return { measurements, moves };
}

// ---------------------------------------------------------------- scenario configs

const RANGES = {
  truth: { force: [2, 8], alpha_deg: [20, 60], beta_deg: [-10, 10], gamma_deg: [-10, 10], y: [-0.01, 0.01], z: [-0.01, 0.01] },
  initial: { force: [3, 7], alpha_deg: [25, 55], beta_deg: [-8, 8], gamma_deg: [-8, 8], y: [-0.005, 0.005], z: [-0.005, 0.005] },
  prior_sigma: { force: [0.3, 2], alpha_deg: [3, 15], beta_deg: [3, 15], gamma_deg: [3, 15], y: [0.003, 0.015], z: [0.003, 0.015] },
  tolerance: { force: [0.01, 0.2], alpha_deg: [0.1, 2], beta_deg: [0.1, 2], gamma_deg: [0.1, 2], y: [0.0001, 0.002], z: [0.0001, 0.002] },
};

function partial(r, ranges, p = 0.4) {
  const o = {};
  for (const k of KEYS6) if (r.chance(p)) o[k] = r.range(...ranges[k]);
  return o;
}

// Scripted moves that keep the true α within [10°, 80°].
function validMoves(r, n, alpha, { tilt = true } = {}) {
  const moves = [];
  let a = alpha;
  for (let i = 0; i < n; i++) {
    const kind = r.weighted([[3, 'turn'], [3, 'reverse'], [tilt ? 3 : 0, 'tilt'], [2, 'combined']]);
    const tiltMove = () => {
      const mag = r.range(5, 26);
      const sign = a + mag <= 80 ? (a - mag >= 10 ? (r.chance(0.5) ? 1 : -1) : 1) : -1;
      a += sign * mag;
      return { tilt_deg: +(sign * mag).toFixed(r.int(0, 6)) };
    };
    if (kind === 'tilt') moves.push(tiltMove());
    else if (kind === 'combined') {
      const parts = r.sample(['turn', 'reverse', tilt ? 'tilt' : 'turn'], r.int(1, 3));
      moves.push([...new Set(parts)].map((p) => (p === 'tilt' ? tiltMove() : p)));
    } else moves.push(kind);
  }
  return moves;
}

function validScenario(r, { forMC = false } = {}) {
  const c = {};
  if (r.chance(0.5)) c.preset = r.pick(PRESETS);
  if (!forMC && r.chance(0.3)) c.truth = partial(r, RANGES.truth);
  if (r.chance(0.25)) c.initial = partial(r, RANGES.initial);
  if (r.chance(0.2)) c.prior_sigma = partial(r, RANGES.prior_sigma);
  if (r.chance(0.15)) c.tolerance = partial(r, RANGES.tolerance);
  if (r.chance(0.2)) { const f = r.range(0.02, 1), m = r.range(0.001, 0.05); c.noise_sigma = [f, f, f, m, m, m].map((v) => v * r.range(0.8, 1.2)); }
  if (r.chance(0.15)) { const f = r.range(0.05, 1), m = r.range(0.002, 0.05); c.measurement_sigma = [f, f, f, m, m, m]; }
  if (r.chance(0.4)) c.samples_per_contact = r.int(2, forMC ? 60 : 300);
  if (r.chance(0.1)) c.sample_period_s = r.range(1e-4, 1e-2);
  if (r.chance(0.15)) { c.geometry = {}; if (r.chance(0.7)) c.geometry.r = r.range(0.005, 0.03); if (r.chance(0.7)) c.geometry.l = r.range(0.05, 0.3); }
  if (r.chance(0.6)) c.seed = r.chance(0.8) ? r.int(0, 1000) : r.int(0, 2 ** 53 - 1);
  if (r.chance(0.2)) c.covariance_update = r.pick(['joseph', 'standard']);
  if (r.chance(0.2)) c.turn_map = r.pick(['paper-eq11', 'fixed-force-direction', 'geometry']);
  if (r.chance(0.25)) c.filter = r.pick(FILTERS);
  if (r.chance(0.05)) c.ukf = { alpha: r.range(0.05, 2), beta: r.range(0, 3), kappa: r.range(-5, 5) };
  if (r.chance(0.5)) c.strategy = r.pick(STRATEGIES);
  // the presets' own moves tilt by +26° (paper) or -35° (experiment): keep the truth's α in band
  if (c.preset && !c.strategy && c.truth?.alpha_deg !== undefined) c.truth.alpha_deg = c.preset === 'experiment' ? r.range(45, 80) : r.range(20, 60);
  const alpha = c.truth?.alpha_deg ?? (c.preset === 'experiment' ? 78 : 38);
  if (c.strategy === 'scripted' || (c.preset && !c.strategy && r.chance(0.3))) c.moves = validMoves(r, r.int(0, 5), alpha);
  if (r.chance(0.2)) c.max_contacts = Math.max(r.int(1, 15), (c.moves?.length ?? (c.preset && !c.strategy ? 3 : 0)) + 1);
  if (r.chance(0.15)) c.tilt_deg = r.range(1, 40);
  if (r.chance(0.1)) c.mismatch = { compliance_deg_per_newton: r.range(0, 0.3), sensor_bias: [0, 0, 0, 0, 0, 0].map((_, i) => r.range(-1, 1) * (i < 3 ? 0.05 : 0.002)) };
  if (r.chance(0.2)) c.record_trace = r.chance(0.5);
  if (!forMC && r.chance(0.08)) {
    for (const k of ['truth', 'strategy', 'noise_sigma', 'samples_per_contact', 'mismatch', 'max_contacts', 'tilt_deg']) delete c[k];
    const rec = recordedData(r, r.int(1, 3), r.int(2, 100));
    c.measurements = rec.measurements;
    c.moves = rec.moves;
  }
  return c;
}

function heavyScenario(r) {
  return r.weighted([
    [3, () => ({ samples_per_contact: 1e6, max_contacts: 1000, record_trace: true })],
    [2, () => ({ strategy: 'scripted', moves: new Array(999).fill(r.pick(['turn', 'reverse'])), max_contacts: 1000, samples_per_contact: r.pick([1e5, 1e6]), record_trace: r.chance(0.5) })],
    [1, () => ({ samples_per_contact: 1e6, strategy: r.pick(['greedy', 'eigen']), max_contacts: 1000 })],
    [1, () => { const rows = modelSamples(r, 1000); const big = []; for (let i = 0; i < 1e6; i++) big.push(rows[i % 1000]); return tag({ measurements: [big], record_trace: r.chance(0.5) }, 'measurements: one contact of 1,000,000 model rows'); }],
    [1, () => tag({ bogus: new Array(7e7) }, '{bogus: new Array(7e7)}')],
    [1, () => { let v = {}; for (let i = 0; i < 1e5; i++) v = { a: v }; return tag({ truth: v }, '{truth: objects nested 100000 deep}'); }],
    [1, () => ({ preset: 'x'.repeat(5e7) })],
  ]);
}

// ---------------------------------------------------------------- CSV text

function fmtNumber(r, v) {
  return r.weighted([
    [4, () => String(v)],
    [2, () => v.toFixed(r.int(0, 8))],
    [1, () => v.toExponential(r.int(0, 10))],
    [1, () => v.toPrecision(r.int(1, 17))],
  ]);
}

function channelName(r, c) {
  const unit = c[0] === 'F' ? 'N' : 'N·m';
  return r.weighted([[6, c], [1, c.toLowerCase()], [1, c.toUpperCase()], [1, `${c} (${unit})`], [1, `${c} [${unit}]`], [1, ` ${c} `]]);
}

// A valid wrench file and what it holds.
function validCsv(r) {
  const hasT = r.chance(0.4);
  const hasC = r.chance(0.4);
  let cols = CHANNELS.map((c, i) => ({ ch: i, name: channelName(r, c) }));
  if (hasT) cols.push({ t: true, name: r.pick(['t', 'time', 'T', 't (s)']) });
  if (hasC) cols.push({ contact: true, name: r.pick(['contact', 'Contact', 'CONTACT']) });
  if (r.chance(0.6)) r.shuffle(cols);
  const delim = r.pick([',', ';', '\t']);
  const eol = r.chance(0.8) ? '\n' : '\r\n';
  const nContacts = hasC ? r.int(1, 4) : 1;
  const expected = [];
  const rows = [];
  for (let c = 0; c < nContacts; c++) {
    const n = r.chance(0.05) ? r.int(200, 2000) : r.int(1, 60);
    const x = randomTruthX(r);
    const samples = modelSamples(r, n, { x, s: c % 2 ? -1 : 1 });
    expected.push([]);
    samples.forEach((row, i) => {
      const fields = row.map((v) => fmtNumber(r, v));
      expected[c].push(fields.map(Number));
      rows.push({ c, i, fields });
    });
  }
  if (hasC && r.chance(0.5)) r.shuffle(rows);
  // re-derive per-contact row order after shuffling
  if (hasC) {
    for (let c = 0; c < nContacts; c++) expected[c] = rows.filter((row) => row.c === c).map((row) => row.fields.map(Number));
  }
  const lines = [];
  if (r.chance(0.2)) lines.push(`# recorded by the fuzzer${r.chance(0.5) ? ', seed whatever' : ''}`);
  if (r.chance(0.1)) lines.push('');
  lines.push(cols.map((c) => c.name).join(delim));
  for (const row of rows) {
    if (r.chance(0.02)) lines.push(r.pick(['', '# comment', '   ', '\t']));
    lines.push(cols.map((col) => (col.t ? fmtNumber(r, row.i * 0.001) : col.contact ? String(row.c + 1) : row.fields[col.ch])).join(delim));
  }
  const text = lines.join(eol) + (r.chance(0.7) ? eol : '');
  return { text, expected, delim };
}

function mutateCsv(r, text, delim) {
  let lines = text.split('\n');
  const pickLine = () => r.int(0, Math.max(0, lines.length - 1));
  const fieldsOf = (i) => lines[i].split(delim);
  const op = r.weighted([
    [2, 'bom'], [2, 'quote'], [2, 'crlf'], [1, 'cr'], [3, 'dropField'], [2, 'addField'], [2, 'dupColumn'], [3, 'emptyField'],
    [4, 'oddNumber'], [2, 'contactValue'], [1, 'swapLines'], [1, 'noHeader'], [1, 'headerOnly'], [1, 'blankLines'],
    [2, 'truncate'], [2, 'flip'], [1, 'dupLines'], [1, 'delimiter'], [1, 'garbage'], [1, 'longField'], [1, 'unknownColumn'],
  ]);
  const setField = (i, k, v) => { const f = fieldsOf(i); f[Math.min(k, f.length - 1)] = v; lines[i] = f.join(delim); };
  const dataLine = () => (lines.length > 1 ? r.int(1, lines.length - 1) : 0);
  switch (op) {
    case 'bom': lines[0] = `\uFEFF${lines[0]}`; break;
    case 'quote': { const i = r.chance(0.5) ? 0 : dataLine(); lines[i] = fieldsOf(i).map((f) => `"${f}"`).join(delim); break; }
    case 'crlf': lines = lines.map((l) => `${l}\r`); break;
    case 'cr': return lines.join('\r');
    case 'dropField': { const i = pickLine(); const f = fieldsOf(i); f.splice(r.int(0, f.length - 1), 1); lines[i] = f.join(delim); break; }
    case 'addField': { const i = pickLine(); lines[i] += delim + r.pick(['0', '', 'x', '1e3']); break; }
    case 'dupColumn': { const f = fieldsOf(0); f.push(r.pick(f)); lines[0] = f.join(delim); break; }
    case 'emptyField': { const i = dataLine(); setField(i, r.int(0, 7), r.pick(['', ' ', '\t'])); break; }
    case 'oddNumber': { const i = dataLine(); setField(i, r.int(0, 7), r.pick(['NaN', 'nan', 'Infinity', 'inf', '-inf', '1e308', '1e309', '-1e308', '1e-400', '5e-324', '0x1p3', '1_0', '+1', '\uFF11', '\u22121', '1e', '.', '-', 'abc', '1.2.3', '  7  ', '1,5', '-0', '.5', '5.', '1e+308'])); break; }
    case 'contactValue': { const f = fieldsOf(0).map((s) => s.trim().toLowerCase()); const k = f.indexOf('contact'); const i = dataLine(); setField(i, k >= 0 ? k : r.int(0, 7), r.pick(['0', '-1', '1.5', '1e6', '1000000', '1000001', '1e7', '9007199254740993', '2', '3', '5', 'NaN'])); break; }
    case 'swapLines': { const i = pickLine(), j = pickLine(); [lines[i], lines[j]] = [lines[j], lines[i]]; break; }
    case 'noHeader': lines.shift(); break;
    case 'headerOnly': lines = [lines[0]]; break;
    case 'blankLines': lines.splice(pickLine(), 0, ...r.pick([[''], ['', ''], ['#'], [' # x'], ['\u00a0']])); break;
    case 'truncate': return text.slice(0, r.int(0, text.length));
    case 'flip': {
      const chars = [...text];
      for (let n = r.int(1, 5); n > 0 && chars.length; n--) chars[r.int(0, chars.length - 1)] = r.pick(['\u0000', ',', ';', '\t', '\n', '"', '\uD800', 'é', '#', ' ', '9', 'e', '-', '\r']);
      return chars.join('');
    }
    case 'dupLines': { const i = dataLine(); const n = Math.min(r.pick([10, 1000, 20000]), Math.floor(4e6 / (lines[i].length + 1))); lines.splice(i, 0, ...new Array(n).fill(lines[i])); break; }
    case 'delimiter': { const i = dataLine(); lines[i] = lines[i].split(delim).join(r.pick([',', ';', '\t', ' '])); break; }
    case 'garbage': lines.splice(pickLine(), 0, r.pick(['garbage', '1,2,3', 'Fx,Fy,Fz,Mx,My,Mz', '\u0000\u0001\u0002', ',,,,,,'])); break;
    case 'longField': { const i = dataLine(); setField(i, r.int(0, 5), r.pick([`1${'0'.repeat(400)}`, `0.${'0'.repeat(5000)}1`, '9'.repeat(1e5), `-${'1'.repeat(320)}`])); break; }
    case 'unknownColumn': { const f = fieldsOf(0); f[r.int(0, f.length - 1)] = r.pick(['Tz', 'Fx2', '', 'force', 'contact', 't', '()', '[N]', 'Fx(N', 'Fx)']); lines[0] = f.join(delim); break; }
    default: break;
  }
  return lines.join('\n');
}

function weirdCsvText(r) {
  return r.weighted([
    [2, () => r.pick(['', '\n', '\r\n', ' ', '#', '# only a comment\n', 'Fx,Fy,Fz,Mx,My,Mz', 'Fx,Fy,Fz,Mx,My,Mz\n', '1,2,3,4,5,6\n7,8,9,10,11,12\n', 'contact,Fx,Fy,Fz,Mx,My,Mz\n0,0,0,0,0,0,0\n'])],
    [2, () => { let s = ''; for (let i = r.int(1, 300); i > 0; i--) s += String.fromCharCode(r.int(0, 0xffff)); return s; }],
    [1, () => { let s = ''; for (let i = r.int(1, 300); i > 0; i--) s += r.pick([',', ';', '\t', '\n', '\r', '"', 'F', 'x', 'M', 'z', '1', '.', 'e', '-', '#', ' ']); return s; }],
    [1, () => `Fx,Fy,Fz,Mx,My,Mz\n${'0,0,0,0,0,0\n'.repeat(r.pick([1, 2, 1000]))}`],
    [1, () => `contact,Fx,Fy,Fz,Mx,My,Mz\n${r.pick(['1000000', '999999', '100000'])},0,0,0,0,0,0\n`],
  ]);
}

function nonStringText(r) {
  return r.weighted([
    [3, () => r.pick([123, 0, -1, NaN, null, undefined, true, 1e308])],
    [2, () => r.pick([[], ['Fx,Fy'], {}, { length: 5 }, { length: 0 }, new String('Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n'), Buffer.from('Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n'), new Uint8Array([70, 120])])],
    [1, () => r.pick([Symbol('csv'), 5n])],
    [1, () => tag(() => 'Fx', 'function () => "Fx"')],
    [1, () => tag({ toString() { return 'Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n'; } }, 'object with toString returning a valid file')],
    [1, () => tag({ get length() { hostileThrow('length getter'); } }, 'object whose length getter throws')],
    [0.6, () => tag({ length: -1 }, '{length: -1}')],
    [0.3, () => { const length = r.pick([2 ** 28, 2 ** 31, 2 ** 32 - 1, 2 ** 32 + 16]); return tag({ length }, `{length: ${length}}`); }],
  ]);
}

// ---------------------------------------------------------------- filterContact inputs

function validPrior(r) {
  const x = [5, 0.66, 0.12, 0.05, 0.009, 0.007].map((v, i) => v + r.normal() * [0.3, 0.05, 0.05, 0.05, 0.002, 0.002][i]);
  const sd = [1, 0.17, 0.17, 0.17, 0.008, 0.008].map((v) => v * Math.exp(r.range(-2, 1)));
  const P = [];
  for (let i = 0; i < 6; i++) P.push(new Array(6).fill(0));
  if (r.chance(0.5)) {
    for (let i = 0; i < 6; i++) P[i][i] = sd[i] * sd[i];
  } else {
    // a random correlation (A Aᵀ normalised) scaled by sd
    const A = [];
    for (let i = 0; i < 6; i++) A.push([0, 0, 0, 0, 0, 0].map(() => r.normal()));
    const C = [];
    for (let i = 0; i < 6; i++) { C.push([]); for (let j = 0; j < 6; j++) { let s = i === j ? 0.5 : 0; for (let k = 0; k < 6; k++) s += A[i][k] * A[j][k]; C[i].push(s); } }
    for (let i = 0; i < 6; i++) for (let j = 0; j < 6; j++) P[i][j] = C[i][j] / Math.sqrt(C[i][i] * C[j][j]) * sd[i] * sd[j];
    for (let i = 0; i < 6; i++) for (let j = 0; j < i; j++) P[i][j] = P[j][i];
  }
  return { x, P };
}

// a real Float64Array we made (not a proxy, not a tagged oddity)
const isF64 = (v) => v instanceof Float64Array && !utilTypes.isProxy(v) && !TAG.has(v);

function flatPrior({ x, P }) { return new Float64Array([...x, ...P.flat()]); }

function genFilter(r, heavy) {
  const { x, P } = validPrior(r);
  const s = r.chance(0.5) ? 1 : -1;
  const g = { r: 0.0125 * r.range(0.5, 2), l: 0.1285 * r.range(0.5, 2) };
  const truth = x.map((v, i) => v + r.normal() * [0.2, 0.03, 0.03, 0.03, 0.002, 0.002][i]);
  const fromData = r.chance(0.5); // R from the samples needs at least 2 of them
  let n = r.chance(0.05) ? r.int(300, 3000) : r.int(fromData ? 2 : 1, 250);
  if (heavy) n = r.pick([1e6, 5e6]);
  const samples = new Float64Array(n * 6);
  if (n <= 1e5) modelSamples(r, n, { x: truth, s, g }).forEach((row, i) => samples.set(row, i * 6));
  else { const w = wrench(truth, s, g); for (let i = 0; i < n; i++) samples.set(w, i * 6); for (let i = 0; i < 6 * n; i += 7) samples[i] += 0.1 * ((i % 13) - 6); }
  if (heavy) tag(samples, `Float64Array(${samples.length}) of model samples`);
  let variances = fromData ? new Float64Array(0) : new Float64Array([0.04, 0.04, 0.04, 1e-4, 1e-4, 1e-4].map((v) => v * Math.exp(r.range(-1, 1))));
  let args = [flatPrior({ x, P }), samples, variances, s, g.r, g.l, r.chance(0.7)];
  let priorOk = true;
  let mode = 'valid';
  if (!heavy && r.chance(0.6)) {
    mode = 'mutated';
    for (let m = r.int(1, 2); m > 0; m--) {
      const which = r.weighted([[5, 'P'], [2, 'x'], [3, 'samples'], [2, 'variances'], [2, 'turn'], [2, 'geometry'], [1, 'joseph'], [3, 'types'], [1, 'argc']]);
      const prior = isF64(args[0]) && args[0].length === 42 ? args[0] : null;
      switch (which) {
        case 'P': {
          if (!prior) break;
          priorOk = false;
          const i = r.int(0, 5), j = r.int(0, 5);
          r.weighted([
            [2, () => { prior[6 + i * 7] = -Math.abs(prior[6 + i * 7]) - r.pick([0, 1e-12, 1]); }],
            [2, () => { const v = r.pick([1, 10, 1e3]) * Math.sqrt(Math.abs(prior[6 + i * 7] * prior[6 + j * 7])); prior[6 + i * 6 + j] = v; prior[6 + j * 6 + i] = v; if (i === j) priorOk = true; }],
            [2, () => { prior[6 + i * 6 + j] += r.pick([1e-3, 1, 1e6]); }],
            [2, () => { for (let k = 0; k < 36; k++) prior[6 + k] = 0; priorOk = true; }],
            [1, () => { const v = x.map(() => r.normal()); for (let a = 0; a < 6; a++) for (let b = 0; b < 6; b++) prior[6 + a * 6 + b] = v[a] * v[b]; priorOk = true; }],
            [1, () => { prior[6 + i * 7] = 0; for (let k = 0; k < 6; k++) { prior[6 + i * 6 + k] = 0; prior[6 + k * 6 + i] = 0; } priorOk = true; }],
            [2, () => { prior[6 + r.int(0, 35)] = extreme(r); }],
            [2, () => { const v = r.pick([1e308, 1e200, 1e-308, 5e-324, 1e-200, 1e150]); for (let k = 0; k < 6; k++) prior[6 + k * 7] = v; for (let a = 0; a < 6; a++) for (let b = 0; b < 6; b++) if (a !== b) prior[6 + a * 6 + b] = 0; priorOk = true; }],
          ]);
          break;
        }
        case 'x': if (prior) prior[r.int(0, 5)] = r.pick([...EXTREMES, 0, -5, 1e6, Math.PI, -Math.PI / 2]); break;
        case 'samples': {
          const smp = args[1];
          if (!isF64(smp)) break;
          r.weighted([
            [2, () => { if (smp.length) smp[r.int(0, smp.length - 1)] = extreme(r); }],
            [1, () => { smp.fill(0); }],
            [1, () => { smp.fill(r.pick([1e308, -1e308, 1e154, 1e-308])); }],
            [2, () => { args[1] = smp.slice(0, Math.max(0, smp.length - r.int(1, 5))); }],
            [1, () => { args[1] = new Float64Array(0); }],
            [1, () => { args[1] = new Float64Array(6).fill(r.pick([0, 1, -1e300])); }],
          ]);
          break;
        }
        case 'variances': args[2] = r.pick([new Float64Array(5).fill(0.01), new Float64Array(7).fill(0.01), new Float64Array(6), new Float64Array(6).fill(-0.01), new Float64Array(6).fill(1e-308), new Float64Array(6).fill(5e-324), new Float64Array(6).fill(1e308), new Float64Array([0.04, 0.04, 0.04, 1e-4, 1e-4, NaN]), new Float64Array(6).fill(Infinity)]); break;
        case 'turn': args[3] = r.pick([0, -0, 2, -2, NaN, Infinity, 1 + 2 ** -52, '1', '-1', true, null, undefined, 5n, {}, tag({ valueOf() { hostileThrow('valueOf'); } }, 'object whose valueOf throws')]); break;
        case 'geometry': args[r.pick([4, 5])] = r.pick([0, -0, -1, 1e-308, 5e-324, 1e308, NaN, Infinity, -Infinity, '0.0125', null, undefined, 5n, 1e6, 1e-12]); break;
        case 'joseph': args[6] = r.pick([0, 1, 'false', '', null, undefined, {}, NaN, 2, Symbol('j'), 5n]); break;
        case 'types': {
          const k = r.int(0, 2);
          const src = isF64(args[k]) ? args[k] : new Float64Array(k === 0 ? 42 : 6);
          args[k] = r.weighted([
            [2, () => Array.from(src)],
            [1, () => new Float32Array(src)],
            [1, () => new Int32Array(src.length)],
            [1, () => new BigInt64Array(src.length)],
            [1, () => new Uint8Array(src.length)],
            [1, () => tag(new DataView(src.buffer), 'DataView over the Float64Array')],
            [1, () => src.buffer],
            [1, () => ({ ...Array.from(src), length: src.length })],
            [1, () => ({ length: src.length })],
            [1, () => r.pick(['1,2,3', 42, null, undefined, {}, true, Symbol('a')])],
            [1, () => tag(new Proxy(src, {}), 'Proxy(Float64Array)')],
            [1, () => { const p = new Proxy(Array.from(src), { get(t, key, rcv) { if (key === '3') hostileThrow('proxy get [3]'); return Reflect.get(t, key, rcv); } }); return tag(p, `Proxy(Array(${src.length})) whose get('3') throws`); }],
            [1, () => { const b = new ArrayBuffer(src.length * 8); const a = new Float64Array(b); a.set(src); structuredClone(b, { transfer: [b] }); return tag(a, 'Float64Array over a detached ArrayBuffer'); }],
            [1, () => { const a = new Float64Array(new SharedArrayBuffer(src.length * 8)); a.set(src); return tag(a, `Float64Array(${src.length}) over a SharedArrayBuffer`); }],
            [1, () => (src.length > 1 ? new Float64Array(src.buffer, src.byteOffset + 8, src.length - 1) : src)],
            [1, () => { const a = Array.from(src); a.length = src.length + 3; return a; }],
            [0.2, () => { const length = r.pick([2 ** 29 + 6, 2 ** 32 / 8 + 1, -1, NaN, 2 ** 53]); return tag({ length }, `array-like {length: ${length}}`); }],
          ]);
          break;
        }
        case 'argc': args = args.slice(0, r.int(0, 6)); break;
        default: break;
      }
    }
  }
  if (!heavy && !GEN.light && r.chance(0.003) && !args.some((a) => TAG.has(a))) {
    mode = 'slow';
    args[r.int(0, 1)] = tag({ length: 2 ** 26 }, '{length: 2**26}');
  }
  if (heavy && r.chance(0.3)) args[0] = tag({ length: 2 ** 28 }, '{length: 2**28}');
  // is the prior we pass a covariance at all? (only for real arrays; never touch hostile ones)
  const p0 = args[0];
  if ((isF64(p0) || (Array.isArray(p0) && !utilTypes.isProxy(p0) && !TAG.has(p0))) && p0.length === 42) {
    priorOk = Array.from(p0).every((v) => typeof v === 'number' && Number.isFinite(v)) && covarianceProblem(rowsOf(p0, 6, 6)) === null;
  }
  // The other filters: any name (or junk) when the case is not held to succeed.
  const expectValid = mode === 'valid' && !heavy;
  if (r.chance(0.3)) args.push(expectValid ? 'ekf' : r.pick([...FILTERS, 'kalman', 5, null, {}]));
  return { mode: heavy ? 'heavy' : mode, args, priorOk, expectValid };
}

// ---------------------------------------------------------------- App sequences

const SETTING_VALID = {
  seed: (r) => String(r.int(0, 100000)),
  tilt_deg: (r) => String(+r.range(1, 40).toFixed(2)),
  noise_force: (r) => String(+r.range(0.02, 1).toFixed(3)),
  noise_moment: (r) => String(+r.range(0.001, 0.05).toFixed(4)),
  prior_angle_deg: (r) => String(+r.range(2, 20).toFixed(2)),
  prior_offset_mm: (r) => String(+r.range(2, 20).toFixed(2)),
  samples: (r) => String(r.int(2, 400)),
  r_mm: (r) => String(+r.range(5, 30).toFixed(2)),
  l_mm: (r) => String(+r.range(50, 300).toFixed(1)),
  initial_force: (r) => String(+r.range(3, 7).toFixed(2)),
  initial_alpha_deg: (r) => String(+r.range(25, 55).toFixed(2)),
  initial_beta_deg: (r) => String(+r.range(-8, 8).toFixed(2)),
  initial_gamma_deg: (r) => String(+r.range(-8, 8).toFixed(2)),
  strategy: (r) => r.pick(STRATEGIES),
  covariance_update: (r) => r.pick(['joseph', 'standard']),
  turn_map: (r) => r.pick(['paper-eq11', 'fixed-force-direction', 'geometry']),
  filter: (r) => r.pick(FILTERS),
};
const SETTING_NAMES = Object.keys(SETTING_VALID);
const MOVE_NAMES = ['turn', 'tilt', 'reverse', 'turn+reverse', 'tilt+turn', 'tilt+reverse', 'turn+tilt+reverse', ' turn ', 'turn + reverse'];
const BAD_MOVES = ['', '+', 'turn+', '+turn', 'TURN', 'spin', 'tilt+tilt', 'turn+turn', 'turn++reverse', 'reverse\u0000', 'turn,reverse', 'tilt:26'];

function badText(r) {
  return r.weighted([
    [4, () => r.pick(['abc', '', ' ', 'NaN', 'nan', 'inf', 'Infinity', '-inf', '1e400', '-1', '0', '-0', '1e-320', '1e308', '-1e308', '4294967496', '9007199254740993', '18446744073709551616', '0x10', '1_000', '\uFF15', ' 5 ', '5abc', '1e', '+7', '.5', '\u0000', '99999999', '1000001', '2'])],
    [1, () => weirdString(r)],
  ]);
}

function nonString(r) {
  return r.weighted([
    [5, () => r.pick([5, 0, -1, NaN, null, undefined, true, [], {}, ['turn'], new String('turn')])],
    [1, () => r.pick([Symbol('s'), 5n])],
    [1, () => tag({ toString() { return 'turn'; } }, 'object with toString() → "turn"')],
    [0.3, () => tag({ length: -1 }, '{length: -1}')],
  ]);
}

function fakeCanvas(r) {
  return r.weighted([
    [3, () => r.pick([undefined, null, {}, 5, 'canvas'])],
    [1, () => tag({ getContext() { return null; }, width: 300, height: 150 }, 'canvas-like whose getContext returns null')],
    [1, () => tag({ getContext() { hostileThrow('getContext'); }, width: 300, height: 150 }, 'canvas-like whose getContext throws')],
    [1, () => {
      const ctx = new Proxy({}, { get: (t, p) => (p === 'canvas' ? undefined : p === 'measureText' ? () => ({ width: 10 }) : () => undefined) });
      return tag({ getContext: () => ctx, width: 300, height: 150 }, 'canvas-like with a no-op 2-D context');
    }],
    [1, () => {
      const ctx = new Proxy({}, { get: () => () => hostileThrow('context method') });
      return tag({ getContext: () => ctx, width: 300, height: 150 }, 'canvas-like whose context methods throw');
    }],
  ]);
}

function validLinkish(r) {
  const c = validScenario(r);
  delete c.measurements;
  const alpha = c.truth?.alpha_deg ?? (c.preset === 'experiment' ? 78 : 38);
  const moves = validMoves(r, r.int(0, 3), alpha, { tilt: false });
  // newer builds take a third argument, which moves were made by hand
  return r.chance(0.3) ? [c, moves, moves.map(() => r.chance(0.5))] : [c, moves];
}

// name → { w: weight, ok: r → args, bad: r → args, heavy: r → args, check }
const APP_METHODS = {
  loadPreset: { w: 4, ok: (r) => [r.pick(PRESETS)], bad: (r) => [r.chance(0.5) ? weirdString(r) : nonString(r)] },
  reset: { w: 2, ok: () => [] },
  resetAll: { w: 1, ok: () => [] },
  undoContact: { w: 3, ok: () => [] },
  stepBack: { w: 3, ok: () => [] },
  randomiseTruth: { w: 2, ok: () => [] },
  setSetting: {
    w: 7,
    ok: (r) => { const n = r.pick(SETTING_NAMES); return [n, SETTING_VALID[n](r)]; },
    bad: (r) => r.weighted([
      [4, () => [r.pick(SETTING_NAMES), badText(r)]],
      [1, () => [r.pick(['bogus', '', 'SEED', 'seed ', '__proto__', 'constructor', 'toString', 'samples_per_contact']), '5']],
      [2, () => [r.pick(SETTING_NAMES), nonString(r)]],
      [1, () => [nonString(r), '5']],
      [0.5, () => []],
    ]),
    heavy: (r) => ['samples', r.pick(['1000000', '999999', '500000'])],
  },
  settings: { w: 2, ok: () => [] },
  step: { w: 8, ok: (r) => [r.int(1, 250)], bad: (r) => [r.pick([0, -1, -0, NaN, 2 ** 32 + 200, 2 ** 32, 1e308, -1e308, Infinity, '5', null, undefined, {}, 5n, 2 ** 31, 0.5])] },
  finishContact: { w: 5, ok: () => [] },
  nextContact: { w: 6, ok: () => [] },
  applyMove: { w: 6, ok: (r) => [r.pick(MOVE_NAMES)], bad: (r) => [r.chance(0.6) ? r.pick(BAD_MOVES) : nonString(r)] },
  state: { w: 4, ok: () => [] },
  scenarioConfig: { w: 1, ok: () => [] },
  loadRecorded: {
    w: 2,
    ok: (r) => [recordedData(r, r.int(1, 3), r.int(2, 80))],
    bad: (r) => {
      const rec = recordedData(r, r.int(1, 3), r.int(2, 20));
      return [r.chance(0.7) ? mutate(r, rec, {}) : r.chance(0.5) ? hostile(r, rec, { allowSlow: false }) : weirdValue(r)];
    },
  },
  result: { w: 2, ok: () => [] },
  readingsCsv: { w: 1, ok: () => [] },
  tracesCsv: { w: 1, ok: () => [] },
  covarianceCsv: { w: 1, ok: () => [] },
  linkState: { w: 1, ok: () => [] },
  replay: {
    w: 3,
    ok: (r) => validLinkish(r),
    bad: (r) => r.weighted([
      [3, () => { const [c, m] = validLinkish(r); return r.chance(0.5) ? [mutate(r, c, { valid: validScenario }), m] : [c, mutate(r, m, {})]; }],
      [1, () => { const [c, m] = validLinkish(r); return r.chance(0.5) ? [hostile(r, c, { allowSlow: false }), m] : [c, hostile(r, { 0: 'turn' }, { allowSlow: false })]; }],
      [1, () => [weirdValue(r), weirdValue(r)]],
    ]),
  },
  replay_own_link: { w: 2, special: true },
  log: { w: 2, ok: () => [] },
  setRace: {
    w: 2,
    ok: (r) => [r.sample(FILTERS, r.int(0, 4))],
    bad: (r) => [r.pick([['ekf', 'kalman'], 'ekf', [1], null, undefined, {}, [['ekf']], 5n])],
  },
  drawTraces: { w: 0.3, ok: (r) => [fakeCanvas(r), r.pick([1, 2, 0, -1, NaN, 1e308]), r.pick([undefined, null, 1, 2, 0, -1, 1e9, NaN, '1', {}])] },
  uncertainty: {
    w: 2,
    ok: (r) => { const a = r.int(0, 5); return [a, (a + r.int(1, 5)) % 6]; },
    bad: (r) => [r.pick([0, 3, 6, -1, NaN, 1.5, 2 ** 53, Infinity, '1', null, undefined, {}, 5n]), r.pick([0, 5, 6, -0, NaN, 'z', null])],
  },
  drawHeatmap: { w: 0.3, ok: (r) => [fakeCanvas(r), r.pick(['raw', 'correlation', 'relative', 'bogus', 5]), r.pick([1, 2, 0, NaN])] },
  free: { w: 0.15, ok: () => [] },
};

// ---------------------------------------------------------------- targets

// A case is { target, mode, heavy, expectValid, steps }. A step is
// { label, kind: 'call'|'new'|'method'|'special', name, args, check, ... }.
function call(name, args, check, extra = {}) { return { label: name, kind: 'call', name, args, check, ...extra }; }

function genRunScenario(r, heavy) {
  if (heavy) return { mode: 'heavy', steps: [call('runScenario', [heavyScenario(r)], 'scenario')] };
  const mode = r.weighted([[30, 'valid'], [40, 'mutated'], [12, 'hostile'], [8, 'weird'], [8, 'edge'], [1, 'repeat'], [3, 'work'], [3, 'bias'], [2, 'recorded']]);
  // N1: work that grows with the square of the contacts must be refused at
  // once, not run (a hang otherwise).
  if (mode === 'work') {
    const cfg = { filter: r.pick(['batch', 'batch', 'ukf', 'iekf']), samples_per_contact: r.pick([40, 200, 2000, 20000]), max_contacts: r.pick([100, 500, 1000]), tolerance: { force: 1e-150 } };
    if (r.chance(0.3)) { cfg.strategy = 'scripted'; cfg.moves = new Array(cfg.max_contacts - 1).fill(r.pick(['turn', 'reverse'])); }
    return { mode, expectValid: false, steps: [call('runScenario', [cfg], 'scenario')] };
  }
  // N4: a sensor bias far past the model: never identified with nonsense.
  if (mode === 'bias') {
    const bias = [0, 0, 0, 0, 0, 0].map(() => (r.chance(0.4) ? r.pick([1, 10, 100, 1e3, 1e5, -1e5, 1e6]) : 0));
    const cfg = { preset: r.pick(PRESETS), mismatch: { sensor_bias: bias }, samples_per_contact: r.pick([20, 200]) };
    return { mode, expectValid: false, steps: [call('runScenario', [cfg], 'scenario')] };
  }
  // Recorded data with a tare and a gate, hostile or not.
  if (mode === 'recorded') {
    const { measurements, moves } = recordedData(r, r.int(1, 4), r.int(3, 60));
    const cfg = { measurements, moves, tare: r.pick([{ samples: r.int(0, 5) }, { readings: modelSamples(r, r.int(0, 4)) }, {}, weirdValue(r)]), gate: r.pick([0.999, 0.5, 0.99999999, 1, 0, NaN, -1, '0.9']) };
    return { mode, expectValid: false, steps: [call('runScenario', [r.chance(0.3) ? mutate(r, cfg) : cfg], 'scenario')] };
  }
  if (mode === 'repeat') {
    const times = 300;
    const cfg = r.chance(0.8) ? hostile(r, validScenario(r), { allowSlow: false, cheap: true }) : mutate(r, validScenario(r), { valid: validScenario });
    return { mode, steps: [{ label: `runScenario ×${times}`, kind: 'repeat', name: 'runScenario', times, args: [cfg], describe: null }] };
  }
  let cfg;
  switch (mode) {
    case 'valid': cfg = validScenario(r); break;
    case 'mutated': cfg = mutate(r, validScenario(r), { valid: validScenario }); break;
    case 'hostile': cfg = hostile(r, validScenario(r)); break;
    case 'weird': cfg = r.chance(0.2) ? r.pick([undefined, null]) : weirdValue(r); break;
    default: {
      cfg = validScenario(r);
      const field = r.pick(['truth', 'initial', 'prior_sigma', 'tolerance', 'noise_sigma', 'measurement_sigma', 'sample_period_s', 'geometry', 'tilt_deg', 'seed', 'max_contacts', 'mismatch']);
      const v = r.pick([0, -0, 1e-308, 5e-324, 1e308, 1e154, 1e-154, 1e200, -1e308, 2 ** 53, 2 ** 32 + 200, 1e-12, 1e12, 89.999999, 1e-7]);
      if (['truth', 'initial', 'prior_sigma', 'tolerance'].includes(field)) cfg[field] = { ...(cfg[field] ?? {}), [r.pick(KEYS6)]: v };
      else if (['noise_sigma', 'measurement_sigma'].includes(field)) { const a = [0.2, 0.2, 0.2, 0.01, 0.01, 0.01]; a[r.int(0, 5)] = v; if (r.chance(0.3)) a.fill(v); cfg[field] = a; }
      else if (field === 'geometry') cfg.geometry = { r: 0.0125, l: 0.1285, [r.pick(['r', 'l'])]: v };
      else if (field === 'mismatch') cfg.mismatch = { compliance_deg_per_newton: r.chance(0.5) ? v : 0.2, sensor_bias: [0, 0, 0, 0, 0, 0].map(() => (r.chance(0.4) ? v : 0)) };
      else cfg[field] = v;
    }
  }
  return { mode, expectValid: mode === 'valid', steps: [call('runScenario', [cfg], 'scenario')] };
}

function validMonteCarlo(r) {
  const c = validScenario(r, { forMC: true });
  delete c.record_trace;
  if (c.strategy === 'scripted' || c.moves) { delete c.strategy; delete c.moves; }
  c.runs = r.int(1, 25);
  if (r.chance(0.6)) c.strategies = r.sample(['random', 'greedy', 'eigen'], r.int(1, 3));
  if (r.chance(0.3)) c.filters = r.sample(FILTERS, r.int(1, 4));
  if (r.chance(0.3)) {
    c.truth_ranges = {};
    const base = { force: [3, 8], alpha_deg: [25, 55], beta_deg: [-10, 10], gamma_deg: [-12, 12], y: [-0.01, 0.01], z: [-0.01, 0.01] };
    for (const k of KEYS6) if (r.chance(0.4)) { const [lo, hi] = base[k]; const a = r.range(lo, hi), b = r.range(lo, hi); c.truth_ranges[k] = [Math.min(a, b), Math.max(a, b)]; }
  }
  // keep the batch cheap: runs × strategies × filters (at their costs) × samples
  const cost = (c.filters ?? ['ekf']).reduce((a, f) => a + { ekf: 1, iekf: 5, ukf: 5, batch: 25 }[f], 0);
  if ((c.samples_per_contact ?? 200) * c.runs * (c.strategies?.length ?? 1) * cost > 20000) c.samples_per_contact = r.int(2, 40);
  return c;
}

function mcConfig(r, mode) {
  switch (mode) {
    case 'valid': return validMonteCarlo(r);
    case 'mutated': return mutate(r, validMonteCarlo(r), { protect: ['runs'], valid: validMonteCarlo });
    case 'hostile': return hostile(r, validMonteCarlo(r), { allowSlow: false });
    case 'weird': return r.chance(0.5) ? weirdValue(r) : { runs: r.int(1, 5), [r.pick(['strategies', 'truth_ranges', 'runs', 'truth', 'measurements', 'record_trace'])]: weirdValue(r) };
    default: {
      const c = validMonteCarlo(r);
      const k = r.pick(KEYS6);
      c.truth_ranges = { [k]: r.pick([[5, 5], [8, 3], [NaN, 1], [0, 1e308], [-1e308, 1e308], [0, 90], [-90, 90], [1], [1, 2, 3], [], ['a', 'b'], [-Infinity, Infinity], [1e-308, 2e-308]]) };
      return c;
    }
  }
}

function genRunMonteCarlo(r, heavy) {
  if (heavy) return { mode: 'heavy', steps: [call('runMonteCarlo', [r.chance(0.7) ? { runs: 100000, strategies: ['random', 'greedy', 'eigen'] } : { runs: 100000, samples_per_contact: 1e6 }], 'any')] };
  const mode = r.weighted([[30, 'valid'], [40, 'mutated'], [12, 'hostile'], [8, 'weird'], [10, 'ranges']]);
  return { mode, expectValid: mode === 'valid', steps: [call('runMonteCarlo', [mcConfig(r, mode)], 'any')] };
}

const OUTCOME_TAMPERING = ['same', 'same', 'start', 'short', 'status', 'contact', 'nan', 'errors', 'extra key', 'plain array', 'proxy', 'getter'];

/** The last `outcomes()` of a case, tampered with as `how` says. */
function tamperedOutcomes(chunk, how) {
  if (!chunk || typeof chunk !== 'object') return chunk;
  const numbers = Float64Array.from(chunk.numbers);
  const copy = { start: chunk.start, numbers, errors: [...chunk.errors] };
  switch (how) {
    case 'start': copy.start += 1; break;
    case 'short': copy.numbers = numbers.subarray(0, Math.max(0, numbers.length - 1)); break;
    case 'status': if (numbers.length) numbers[1] = 7; break;
    case 'contact': if (numbers.length) numbers[2] = 1e9; break;
    case 'nan': numbers.fill(NaN); break;
    case 'errors': copy.errors.push('run 1: invented'); break;
    case 'extra key': copy.more = 1; break;
    case 'plain array': copy.numbers = [...numbers]; break;
    case 'proxy': return new Proxy(copy, { get(t, k) { if (k === 'numbers') throw new Error('trap'); return t[k]; } });
    case 'getter': Object.defineProperty(copy, 'errors', { enumerable: true, get() { throw new Error('getter'); } }); break;
    default: break;
  }
  return copy;
}

function genMonteCarloClass(r, heavy) {
  const mode = heavy ? 'heavy' : r.weighted([[40, 'valid'], [35, 'mutated'], [10, 'hostile'], [5, 'weird'], [10, 'ranges']]);
  const cfg = heavy ? { runs: 100000, strategies: ['random', 'greedy', 'eigen'] } : mcConfig(r, mode);
  const steps = [{ label: 'new MonteCarlo', kind: 'new', name: 'MonteCarlo', args: [cfg], check: 'any' }];
  const n = heavy ? 2 : r.int(1, 8);
  for (let i = 0; i < n; i++) {
    const m = heavy ? 'step' : r.weighted([[2, 'total'], [5, 'step'], [3, 'result'], [2, 'csv'], [1, 'table'], [0.3, 'free'], [2, 'outcomes'], [2, 'record']]);
    if (m === 'step') steps.push({ label: 'step', kind: 'method', name: 'step', args: [heavy ? 2 ** 32 - 1 : r.pick([0, 1, 2, 5, 10, 100, -1, NaN, 2 ** 32 + 3, 1e308, '3', undefined, -0, 0.5])], check: 'any' });
    else if (m === 'outcomes') steps.push({ label: 'outcomes', kind: 'method', name: 'outcomes', args: [r.pick([0, 0, 1, 5, -1, NaN, '2', 1e308, undefined]), r.pick([0, 1, 3, 10, -1, NaN, 2 ** 32, undefined])], check: 'any' });
    // A chunk as a worker sends it, tampered with or not, or anything at all.
    else if (m === 'record') steps.push({ label: 'record', kind: 'method', name: 'record', args: [r.chance(0.8) ? `<outcomes:${r.pick(OUTCOME_TAMPERING)}>` : weirdValue(r)], check: 'any' });
    else steps.push({ label: m, kind: 'method', name: m, args: [], check: 'any' });
  }
  return { mode, expectValid: false, steps };
}

function genFilterContact(r, heavy) {
  const f = genFilter(r, heavy);
  return { mode: f.mode, expectValid: f.expectValid, steps: [call('filterContact', f.args, 'filter', { priorOk: f.priorOk })] };
}

function genExplainSample(r, heavy) {
  const mode = heavy ? 'heavy' : r.weighted([[40, 'valid'], [35, 'mutated'], [10, 'hostile'], [15, 'weird']]);
  const cfg = heavy ? heavyScenario(r)
    : mode === 'valid' ? validScenario(r)
      : mode === 'mutated' ? mutate(r, validScenario(r), { valid: validScenario })
        : mode === 'hostile' ? hostile(r, validScenario(r), { allowSlow: false }) : weirdValue(r);
  const index = () => (r.chance(0.7) ? r.int(1, 4) : r.pick([0, -1, 0.5, NaN, Infinity, 2 ** 32 + 1, 1e308, '1', null, undefined, {}]));
  return { mode, expectValid: false, steps: [call('explainSample', [cfg, index(), r.chance(0.7) ? r.int(1, 200) : index()], 'any')] };
}

function genParseCsv(r, heavy) {
  if (heavy) {
    const text = r.weighted([
      [2, () => `Fx,Fy,Fz,Mx,My,Mz\n${'0.1,-3.3,-3.7,0.34,0,0\n'.repeat(r.pick([1e6, 1e6 + 1]))}`],
      [1, () => 'x'.repeat(50 * 1024 * 1024 + 1)],
      [1, () => `Fx,Fy,Fz,Mx,My,Mz\n${'1'.repeat(1e7)},0,0,0,0,0\n`],
      [1, () => `contact,Fx,Fy,Fz,Mx,My,Mz\n${Array.from({ length: 2e5 }, (_, i) => `${(i % 1000) + 1},0,-3.3,-3.7,0.34,0,0`).join('\n')}\n`],
    ]);
    return { mode: 'heavy', steps: [call('parseWrenchCsv', [text], 'csv')] };
  }
  const mode = r.weighted([[30, 'valid'], [45, 'mutated'], [10, 'weird'], [10, 'non-string'], [5, 'extra-args']]);
  switch (mode) {
    case 'valid': { const v = validCsv(r); return { mode, expectValid: true, steps: [call('parseWrenchCsv', [v.text], 'csv', { expected: v.expected })] }; }
    case 'mutated': {
      const v = validCsv(r);
      let t = v.text;
      for (let m = r.int(1, 3); m > 0; m--) t = mutateCsv(r, t, v.delim);
      return { mode, steps: [call('parseWrenchCsv', [t], 'csv')] };
    }
    case 'weird': return { mode, steps: [call('parseWrenchCsv', [weirdCsvText(r)], 'csv')] };
    case 'non-string': return { mode, steps: [call('parseWrenchCsv', [nonStringText(r)], 'csv')] };
    default: { const v = validCsv(r); return { mode, expectValid: true, steps: [call('parseWrenchCsv', [v.text, weirdValue(r), weirdValue(r)], 'csv', { expected: v.expected })] }; }
  }
}

// Real loggers' formats of a generated contact: each writes the readings
// in its own names and units; `expected` holds them in SI, and `quantum`
// the rounding a format adds (counts are whole numbers).
const UNIT_FACTORS = {
  force: [['N', 1], ['kN', 1000], ['lbf', 4.4482216152605]],
  torque: [['N·m', 1], ['N·mm', 1e-3], ['N-cm', 1e-2], ['lbf·in', 0.1129848290276167], ['ft-lbf', 1.3558179483314004]],
};
function validLog(r) {
  const n = r.int(2, 80);
  const samples = modelSamples(r, n, { x: randomTruthX(r), s: r.chance(0.5) ? 1 : -1 });
  const format = r.pick(['ati', 'ros', 'units']);
  const lines = [];
  let options = {};
  let quantum = 0;
  if (format === 'ati') {
    const cpf = r.pick([1e6, 1e3, 2.5e5]);
    const cpt = r.pick([1e6, 1e4, 1e9]);
    lines.push('Net F/T Data Log', `Counts per Force:,${cpf}`, `Counts per Torque:,${cpt}`, 'Force Units:,N', 'Torque Units:,N-m', '');
    lines.push('Status (hex),RDT Sequence,F/T Sequence,Fx,Fy,Fz,Tx,Ty,Tz,Time');
    samples.forEach((z, k) => lines.push(`0x00000000,${k},${k},${z.map((v, c) => Math.round(v * (c < 3 ? cpf : cpt))).join(',')},10:15:00.${String(k).padStart(3, '0')} AM`));
    options = { force_unit: 'counts', torque_unit: 'counts', counts_per_force: cpf, counts_per_torque: cpt };
    quantum = 1 / Math.min(cpf, cpt);
  } else if (format === 'ros') {
    lines.push('%time,field.header.seq,field.header.stamp,field.header.frame_id,field.wrench.force.x,field.wrench.force.y,field.wrench.force.z,field.wrench.torque.x,field.wrench.torque.y,field.wrench.torque.z');
    samples.forEach((z, k) => { const t = 1700000000000000000n + BigInt(k) * 1000000n; lines.push(`${t + 350000n},${k},${t},ft_sensor,${z.join(',')}`); });
  } else {
    const [fu, ff] = r.pick(UNIT_FACTORS.force);
    const [tu, tf] = r.pick(UNIT_FACTORS.torque);
    const names = CHANNELS.map((c, i) => `${r.pick([c, c.replace('M', 'T')])} ${r.chance(0.5) ? '(' : '['}${i < 3 ? fu : tu}${r.chance(0.5) ? ')' : ']'}`);
    if (r.chance(0.3)) lines.push('# a lab logger');
    lines.push(['t (ms)', ...names].join(','));
    samples.forEach((z, k) => lines.push([k * 2, ...z.map((v, c) => v / (c < 3 ? ff : tf))].join(',')));
  }
  return { text: `${lines.join('\n')}\n`, options, quantum, expected: [samples] };
}

function genImportCsv(r, heavy) {
  if (heavy) return genParseCsv(r, heavy);
  const mode = r.weighted([[35, 'valid'], [30, 'mutated'], [15, 'bad-options'], [10, 'header'], [10, 'weird']]);
  const v = validLog(r);
  switch (mode) {
    case 'valid': return { mode, expectValid: true, steps: [call('importWrenchCsv', [v.text, v.options], 'import', { expected: v.expected, quantum: v.quantum })] };
    case 'mutated': {
      let t = v.text;
      for (let m = r.int(1, 3); m > 0; m--) t = mutateCsv(r, t, ',');
      return { mode, steps: [call('importWrenchCsv', [t, r.chance(0.7) ? v.options : mutate(r, { ...v.options, columns: { Fx: 'Fx' } })], 'import')] };
    }
    case 'bad-options': return { mode, steps: [call('importWrenchCsv', [v.text, r.chance(0.5) ? hostile(r, v.options, { allowSlow: false }) : weirdValue(r)], 'import')] };
    case 'header': return { mode, steps: [call('wrenchCsvHeader', [r.chance(0.8) ? v.text : weirdCsvText(r), r.chance(0.8) ? v.options : weirdValue(r)], 'any')] };
    default: return { mode, steps: [call('importWrenchCsv', [weirdCsvText(r), r.chance(0.5) ? undefined : weirdValue(r)], 'import')] };
  }
}

function genApp(r, heavy) {
  const steps = [{ label: 'new App', kind: 'new', name: 'App', args: [], check: 'any' }];
  const names = Object.keys(APP_METHODS);
  const weights = names.map((n) => [APP_METHODS[n].w, n]);
  const n = r.int(5, 30);
  let heavyAt = heavy ? r.int(0, n - 1) : -1;
  for (let i = 0; i < n; i++) {
    if (i === heavyAt) {
      steps.push({ label: 'setSetting', kind: 'method', name: 'setSetting', args: APP_METHODS.setSetting.heavy(r), check: 'any' });
      for (const m of r.sample(['finishContact', 'nextContact', 'result', 'tracesCsv', 'readingsCsv', 'nextContact', 'finishContact', 'log'], 5)) steps.push({ label: m, kind: 'method', name: m, args: [], check: 'any' });
      continue;
    }
    const name = r.weighted(weights);
    const spec = APP_METHODS[name];
    if (spec.special) { steps.push({ label: name, kind: 'special', name, args: [], check: 'any' }); continue; }
    const args = spec.bad && r.chance(0.3) ? spec.bad(r) : spec.ok(r);
    if (r.chance(0.02)) args.push(weirdValue(r));
    steps.push({ label: name, kind: 'method', name, args, check: 'any' });
  }
  return { mode: heavy ? 'heavy' : 'sequence', expectValid: false, steps };
}

const TARGETS = {
  runScenario: { w: 26, gen: genRunScenario },
  runMonteCarlo: { w: 6, gen: genRunMonteCarlo },
  MonteCarlo: { w: 7, gen: genMonteCarloClass },
  filterContact: { w: 18, gen: genFilterContact },
  parseWrenchCsv: { w: 15, gen: genParseCsv },
  importWrenchCsv: { w: 12, gen: genImportCsv },
  App: { w: 22, gen: genApp },
  explainSample: { w: 6, gen: genExplainSample },
};
const TARGET_NAMES = Object.keys(TARGETS);

// generator settings of the case being made
const GEN = { light: false };

function makeCase(opts, k) {
  GEN.light = !!opts.light;
  const r = new Rng(opts.seed, k);
  const names = opts.only ?? TARGET_NAMES;
  const target = r.weighted(names.map((n) => [TARGETS[n].w, n]));
  const heavy = !opts.light && r.float() < opts.heavyRate;
  const c = TARGETS[target].gen(new Rng(opts.seed, k, 1), heavy);
  c.target = target;
  c.k = k;
  c.heavy = heavy;
  c.describe = (upto) => {
    const steps = c.steps.map((s) => ({ ...s, describe: () => describeStep(s) }));
    return describeSteps(steps, upto);
  };
  return c;
}

function describeStep(s) {
  const args = (s.args ?? []).map((a) => describe(a)).join(', ');
  switch (s.kind) {
    case 'new': return `${s.name === 'App' ? 'app' : 'mc'} = new ${s.name}(${args})`;
    case 'method': return `.${s.name}(${args})`;
    case 'repeat': return `${s.times} × ${s.name}(${args}), then the stack probe`;
    case 'special':
      if (s.name === 'replay_own_link') return '.replay(<.linkState().config>, <.linkState().moves>)';
      return `${s.name}(${args})`;
    default: return `${s.name}(${args})`;
  }
}

// ---------------------------------------------------------------- the worker: running cases

function loadPackage(dir, fresh = false) {
  const require = createRequire(import.meta.url);
  const file = path.join(dir, 'contact_ekf.js');
  if (fresh) delete require.cache[require.resolve(file)];
  return require(file);
}

// Nesting that a fresh instance reads without trouble (this build traps
// above ~9300 levels: ~110 bytes of its 1 MB wasm stack per level). A trap on
// it later means the wasm stack pointer leaked, e.g. after exceptions
// unwound through the wasm frames without restoring it.
const PROBE_DEPTH = 4000;
let probeValue = null;

function makeRunner(pkg, { probe = true, memBytes = () => null } = {}) {
  const has = (n) => typeof pkg[n] === 'function';
  const stackProbe = () => {
    if (!probe || !has('runScenario')) return null;
    if (!probeValue) { probeValue = []; for (let i = 0; i < PROBE_DEPTH; i++) probeValue = [probeValue]; }
    try {
      pkg.runScenario({ bogus: probeValue });
      return null;
    } catch (e) {
      const c = classifyThrow(e);
      return c.cls === 'trap' ? `stack probe runScenario({bogus: arrays nested ${PROBE_DEPTH} deep}), fine on a fresh instance, now traps (${c.message}): the wasm stack has leaked` : null;
    }
  };
  let baseline = null;
  if (has('runScenario')) {
    const res = pkg.runScenario({ preset: 'paper-seq1' });
    baseline = { fingerprint: res?.fingerprint, identified: res?.identified };
  }
  // A global canary: the paper's first sequence gives the same bits as on a fresh instance.
  const canary = () => {
    if (!has('runScenario')) return null;
    try {
      const res = pkg.runScenario({ preset: 'paper-seq1' });
      if (res?.identified !== true) return `canary runScenario({preset: "paper-seq1"}) returned identified: ${describe(res?.identified)}`;
      if (baseline.fingerprint !== undefined && res.fingerprint !== baseline.fingerprint) return `canary fingerprint changed: ${describe(res.fingerprint)} (fresh instance: ${describe(baseline.fingerprint)})`;
      return null;
    } catch (e) {
      return `canary runScenario({preset: "paper-seq1"}) threw ${messageOf(e)}`;
    }
  };
  const panicked = () => {
    if (!has('hasPanicked')) return false;
    try { return pkg.hasPanicked() === true; } catch { return true; }
  };
  const panicMessage = () => {
    if (!has('panicMessage')) return '';
    try { const m = pkg.panicMessage(); return m ? `: ${String(m).slice(0, 300)}` : ''; } catch { return ''; }
  };

  function runCase(c) {
    const calls = [];
    let obj = null;
    let objName = null;
    let freed = false;
    let lastOutcomes;
    let stop = false;
    let restart = false;
    for (let i = 0; i < c.steps.length && !stop; i++) {
      const s = c.steps[i];
      const rec = { i, label: s.label };
      if (s.kind === 'repeat') {
        // the same failing call many times on one instance: error paths must not leak
        if (!has(s.name)) { rec.cls = 'skipped'; calls.push(rec); continue; }
        let before = null; // after the first call: one-off growth of the memory is no leak
        const t0 = performance.now();
        let trapped = null;
        let errors = 0;
        for (let j = 0; j < s.times && !trapped; j++) {
          if (j === 1) before = memBytes();
          try { pkg[s.name](...s.args); } catch (e) {
            const c = classifyThrow(e);
            if (c.cls === 'trap') trapped = `${c.message} on call ${j + 1} of ${s.times}`;
            else errors++;
          }
        }
        rec.ms = performance.now() - t0;
        if (trapped) Object.assign(rec, { cls: 'trap', message: trapped });
        else {
          const why = stackProbe();
          const grew = before != null ? memBytes() - before : 0;
          if (why) Object.assign(rec, { cls: 'trap', message: `poisoned: ${why} (after ${s.times} calls, ${errors} errors)` });
          else if (grew > 16 * 2 ** 20) Object.assign(rec, { cls: 'bad', message: `wasm memory grew by ${(grew / 2 ** 20).toFixed(1)} MB over calls 2..${s.times} (${errors} errors): a leak` });
          else Object.assign(rec, errors ? { cls: 'error', message: `${errors} of ${s.times} calls threw` } : { cls: 'result' });
        }
        if (panicked()) Object.assign(rec, { cls: 'trap', message: `hasPanicked() is true${panicMessage()}${rec.message ? ` (after ${rec.message})` : ''}` });
        calls.push(rec);
        if (rec.cls === 'trap') { stop = true; restart = true; }
        continue;
      }
      let fn;
      let args = s.args;
      if (s.kind === 'call') {
        if (!has(s.name)) { rec.cls = 'skipped'; calls.push(rec); continue; }
        fn = () => pkg[s.name](...args);
      } else if (s.kind === 'new') {
        if (!has(s.name)) { rec.cls = 'skipped'; calls.push(rec); stop = true; continue; }
        fn = () => new pkg[s.name](...args);
      } else if (s.kind === 'method') {
        if (!obj) { rec.cls = 'skipped'; calls.push(rec); continue; }
        if (typeof obj[s.name] !== 'function') { rec.cls = 'skipped'; calls.push(rec); continue; }
        args = args.map((a) => (typeof a === 'string' && a.startsWith('<outcomes:') ? tamperedOutcomes(lastOutcomes, a.slice(10, -1)) : a));
        fn = () => obj[s.name](...args);
      } else if (s.name === 'replay_own_link') {
        if (!obj || typeof obj.replay !== 'function' || typeof obj.linkState !== 'function') { rec.cls = 'skipped'; calls.push(rec); continue; }
        fn = () => { const ls = obj.linkState(); return obj.replay(ls.config, ls.moves, ...(ls.by_hand !== undefined ? [ls.by_hand] : [])); };
      }
      const t0 = performance.now();
      let out;
      try {
        const value = fn();
        out = { cls: 'result' };
        if (s.kind === 'new') { obj = value; objName = s.name; }
        else if (s.name === 'free' && s.kind === 'method') freed = true;
        else if (s.name === 'outcomes') lastOutcomes = value;
        const why = s.kind === 'new' ? null : CHECKS[s.check ?? 'any'](value, s);
        if (why) out = { cls: 'bad', message: why };
      } catch (e) {
        out = classifyThrow(e);
        if (s.kind === 'new') stop = true;
      }
      rec.ms = performance.now() - t0;
      Object.assign(rec, out);
      if (out.cls === 'error') {
        // poisoned? the object still answers, and a fresh-looking scenario still gives the same bits
        let poison = null;
        if (obj && !freed && objName === 'App' && typeof obj.state === 'function') {
          try { obj.state(); } catch (e) { poison = `app.state() after the error threw ${messageOf(e)}`; }
        }
        if (obj && !freed && objName === 'MonteCarlo' && typeof obj.total === 'function') {
          try { obj.total(); } catch (e) { poison = `mc.total() after the error threw ${messageOf(e)}`; }
        }
        poison = poison ?? canary();
        if (!poison && out.note?.startsWith('the exception a hostile input threw')) poison = stackProbe();
        if (poison) Object.assign(rec, { cls: 'trap', poisoned: true, message: `poisoned: ${poison} (after ${out.message})` });
      }
      if (panicked()) Object.assign(rec, { cls: 'trap', message: `hasPanicked() is true${panicMessage()}${rec.message ? ` (after ${rec.message})` : ''}` });
      calls.push(rec);
      if (rec.cls === 'trap') { stop = true; restart = true; }
    }
    if (obj && !freed && !restart) {
      try { obj.free(); } catch { /* counted elsewhere if it matters */ }
    }
    return { calls, restart };
  }
  return { runCase, baseline, stackProbe, exports: Object.keys(pkg).filter((k) => !k.startsWith('__')) };
}

function worst(calls) {
  const order = ['trap', 'bad', 'error', 'result', 'skipped'];
  for (const c of order) if (calls.some((x) => x.cls === c)) return c;
  return 'skipped';
}

async function workerMain() {
  const { opts } = workerData;
  const panicText = [];
  console.error = (...a) => { if (panicText.length < 4) panicText.push(a.map((x) => String(x)).join(' ').slice(0, 600)); };
  console.warn = console.error;
  // Catch the package's WebAssembly instance to read its memory size (the
  // glue does not export it).
  let memory = null;
  let probeOk = workerData.probeOk ?? true;
  let calibrated = workerData.probeOk !== undefined;
  const load = (fresh) => {
    const instances = [];
    const OrigInstance = WebAssembly.Instance;
    const OrigModule = WebAssembly.Module;
    if (workerData.module instanceof OrigModule) {
      WebAssembly.Module = function Module(bytes) {
        // the parent's compilation of the same file
        return bytes?.byteLength === workerData.moduleBytes ? workerData.module : new OrigModule(bytes);
      };
      Object.assign(WebAssembly.Module, { exports: OrigModule.exports, imports: OrigModule.imports, customSections: OrigModule.customSections });
      WebAssembly.Module.prototype = OrigModule.prototype;
    }
    WebAssembly.Instance = function Instance(module, imports) {
      const inst = new OrigInstance(module, imports);
      instances.push(inst);
      return inst;
    };
    WebAssembly.Instance.prototype = OrigInstance.prototype;
    try {
      const memBytes = () => (memory ? memory.buffer.byteLength : null);
      let r = makeRunner(loadPackage(opts.pkg, fresh), { probe: probeOk, memBytes });
      // the stack probe must pass on a fresh instance, else this build cannot use it
      if (probeOk && !calibrated) {
        calibrated = true;
        if (r.stackProbe()) {
          probeOk = false;
          instances.length = 0;
          r = makeRunner(loadPackage(opts.pkg, true), { probe: false, memBytes });
        }
      }
      memory = instances.map((i) => i.exports?.memory).find((m) => m instanceof WebAssembly.Memory) ?? null;
      return r;
    } finally {
      WebAssembly.Instance = OrigInstance;
      WebAssembly.Module = OrigModule;
    }
  };
  let runner;
  try {
    runner = load(false);
  } catch (e) {
    parentPort.postMessage({ type: 'fatal', message: `could not load ${opts.pkg}: ${messageOf(e)}\n${e?.stack ?? ''}` });
    return;
  }
  const mem = () => ({ rss: process.memoryUsage().rss, wasm: memory ? memory.buffer.byteLength : null });
  panicText.length = 0;
  // Warm up (while the active worker runs, this one is the spare): valid
  // inputs of every target from a separate seed, so that a fresh worker does
  // not pay for cold code on the cases that count. They are not recorded; if
  // one of them traps, the package is loaded afresh.
  if (opts.warmup > 0) {
    const warm = { ...opts, seed: 0x5eed, light: true, heavyRate: 0, only: null };
    let bad = false;
    for (let k = 1, n = 0; n < opts.warmup && k < opts.warmup * 20; k++) {
      const c = makeCase(warm, k);
      if (c.mode !== 'valid' && c.mode !== 'sequence') continue;
      n++;
      if (runner.runCase(c).restart) { bad = true; break; }
    }
    if (bad) runner = load(true);
  }
  parentPort.postMessage({ type: 'ready', exports: runner.exports, baseline: runner.baseline, probeOk, ...mem() });
  const { from, to, list } = await new Promise((resolve) => parentPort.once('message', resolve));
  parentPort.postMessage({ type: 'mem', start: true, k: list ? list[0] : from, ...mem() });
  const ks = list ?? null;
  const count = ks ? ks.length : to - from + 1;
  for (let idx = 0; idx < count; idx++) {
    const k = ks ? ks[idx] : from + idx;
    let c;
    try {
      c = makeCase(opts, k);
    } catch (e) {
      parentPort.postMessage({ type: 'fatal', message: `the generator failed on case ${k} (a harness bug): ${e?.stack ?? e}` });
      return;
    }
    parentPort.postMessage({ type: 'begin', k });
    const t0 = performance.now();
    let { calls, restart } = runner.runCase(c);
    const ms = performance.now() - t0;
    if (!restart && (idx + 1) % 250 === 0) {
      const why = runner.stackProbe();
      if (why) { calls.push({ i: calls.length, label: 'stack probe', cls: 'trap', message: `poisoned: ${why} (noticed after case ${k})` }); restart = true; }
    }
    const cls = worst(calls);
    const msg = { type: 'case', k, target: c.target, mode: c.mode, heavy: c.heavy, cls, ms, restart, calls: calls.map((x) => ({ i: x.i, label: x.label, cls: x.cls, message: x.message, note: x.note, ms: x.ms })) };
    // Descriptions only where they are needed (they can be long).
    const interesting = calls.find((x) => x.cls === 'trap' || x.cls === 'bad') ?? (c.expectValid ? calls.find((x) => x.cls === 'error') : null) ?? calls.find((x) => x.cls === 'error' && x.note);
    msg.expectValid = !!c.expectValid;
    if (interesting || ms > opts.slow * 1000) msg.desc = c.describe(interesting ? interesting.i + 1 : undefined);
    else if (calls.some((x) => x.cls === 'error')) msg.errorDesc = c.describe(calls.findIndex((x) => x.cls === 'error') + 1).slice(0, 600);
    // a panic message (console_error_panic_hook writes it with console.error) explains a trap
    if (restart && panicText.length) {
      const text = panicText.join(' | ').replace(/\s+/g, ' ').replace(/ Stack: .*/, '').replace(/\/rustc\/[0-9a-f]+\//g, '');
      msg.calls.find((x) => x.cls === 'trap').message += ` [console.error: ${text.slice(0, 300)}]`;
    }
    panicText.length = 0;
    if ((idx + 1) % 1000 === 0) parentPort.postMessage({ type: 'mem', k, ...mem() });
    if (opts.reuseWorker) { msg.restart = false; msg.reinstantiated = restart; }
    parentPort.postMessage(msg);
    if (restart && !opts.reuseWorker) return; // the parent moves on to a fresh worker
    if (restart) {
      // --reuse-worker: a fresh instance of the package in this worker
      try {
        runner = load(true);
      } catch (e) {
        parentPort.postMessage({ type: 'fatal', message: `could not reload ${opts.pkg}: ${messageOf(e)}` });
        return;
      }
    }
  }
  parentPort.postMessage({ type: 'done', ...mem() });
}

// ---------------------------------------------------------------- the parent

function newStats() {
  const t = {};
  for (const n of TARGET_NAMES) t[n] = { cases: 0, calls: 0, ms: 0, counts: Object.fromEntries([...CLASSES, 'skipped'].map((c) => [c, 0])), caseCounts: Object.fromEntries([...CLASSES, 'skipped'].map((c) => [c, 0])), examples: Object.fromEntries(CLASSES.map((c) => [c, []])), errorKinds: new Map(), notes: new Map(), errOnValid: [], errOnValidCount: 0, slow: [] };
  return t;
}

async function parentMain(opts) {
  const started = performance.now();
  const list = opts.caseList.length ? opts.caseList : null;
  const first = list ? null : opts.from;
  const last = list ? null : opts.from + opts.cases - 1;
  const say = (...a) => { if (!opts.quiet) console.log(...a); };
  console.log(`contact-ekf fuzz: seed ${opts.seed}, ${list ? `case${list.length > 1 ? 's' : ''} ${list.join(', ')}` : `cases ${first}..${last}`}, pkg ${opts.pkg}${opts.light ? ', light' : ''}, timeout ${opts.timeout} s${opts.only ? `, only ${opts.only.join(',')}` : ''}`);
  const stats = newStats();
  const kinds = new Map(); // signature → { target, cls, message, count, first: {k, desc}, rerun }
  const memSamples = [];
  let workers = 0;
  let exportsSeen = null;
  let baselineSeen = null;
  let done = 0;
  const total = list ? list.length : opts.cases;
  const progressEvery = Math.max(1000, Math.ceil(total / 20 / 1000) * 1000);
  let lastProgress = 0;

  const record = (m) => {
    const st = stats[m.target];
    st.cases++;
    st.ms += m.ms;
    st.caseCounts[m.cls]++;
    for (const c of m.calls) {
      st.calls++;
      st.counts[c.cls]++;
      if (c.cls === 'error') {
        const key = normalise(c.message);
        const e = st.errorKinds.get(key) ?? { count: 0, example: c.message, k: m.k };
        e.count++;
        st.errorKinds.set(key, e);
        if (st.examples.error.length < opts.examples && !st.examples.error.some((x) => normalise(x.message) === key)) st.examples.error.push({ k: m.k, message: c.message, desc: m.desc ?? m.errorDesc });
        if (c.note) {
          const n = st.notes.get(c.note) ?? { count: 0, k: m.k, message: c.message, desc: m.desc ?? m.errorDesc };
          n.count++;
          st.notes.set(c.note, n);
        }
        if (m.expectValid) {
          st.errOnValidCount++;
          if (st.errOnValid.length < opts.examples) st.errOnValid.push({ k: m.k, message: c.message, desc: m.desc });
        }
      }
      if (c.cls === 'trap' || c.cls === 'bad') {
        if (st.examples[c.cls].length < opts.examples) st.examples[c.cls].push({ k: m.k, call: c.label, message: c.message, desc: m.desc });
        const sig = `${m.target}|${c.cls}|${c.label}|${normalise(String(c.message).replace(/ \(after .*\)$/, ''))}`;
        const kd = kinds.get(sig) ?? { target: m.target, cls: c.cls, call: c.label, message: c.message, count: 0, first: { k: m.k, desc: m.desc } };
        kd.count++;
        kinds.set(sig, kd);
      }
    }
    if (m.ms > opts.slow * 1000) st.slow.push({ k: m.k, ms: m.ms, mode: m.mode, desc: (m.desc ?? '').slice(0, 300) });
    done++;
    if (opts.caseList.length) printCaseDetail(m, opts);
    if (done - lastProgress >= progressEvery) {
      lastProgress = done;
      const s = (performance.now() - started) / 1000;
      const fails = Object.values(stats).reduce((a, x) => a + x.caseCounts.trap + x.caseCounts.hang + x.caseCounts.bad, 0);
      say(`  ${done} cases, ${s.toFixed(1)} s, rss ${(process.memoryUsage().rss / 2 ** 20).toFixed(0)} MB (parent), ${workers} worker(s), failing cases so far ${fails}`);
    }
  };

  const recordHang = (k, why) => {
    const c = makeCase(opts, k);
    const desc = c.describe();
    const st = stats[c.target];
    st.cases++;
    st.calls++;
    st.counts.hang++;
    st.caseCounts.hang++;
    st.ms += opts.timeout * 1000;
    const message = why;
    if (st.examples.hang.length < opts.examples) st.examples.hang.push({ k, message, desc });
    const sig = `${c.target}|hang|${c.mode}`;
    const kd = kinds.get(sig) ?? { target: c.target, cls: 'hang', call: c.mode, message, count: 0, first: { k, desc } };
    kd.count++;
    kinds.set(sig, kd);
    done++;
    if (opts.caseList.length) console.log(`case ${k} (${c.target}, ${c.mode}): HANG ${why}\n  input: ${desc}`);
  };

  // Run cases [from..to] (or the list) in workers, moving to a fresh worker
  // after a trap or a hang. A spare worker loads the package meanwhile, so
  // that a restart costs nothing on the critical path.
  // The compiled package, shared with every worker (V8 shares its code, so
  // a new worker does not compile and tier up the module again).
  let sharedModule = null;
  let moduleBytes = null;
  try {
    const bytes = fs.readFileSync(path.join(opts.pkg, 'contact_ekf_bg.wasm'));
    sharedModule = new WebAssembly.Module(bytes);
    moduleBytes = bytes.byteLength;
  } catch { /* each worker compiles it itself */ }
  let probeOkSeen; // the first worker finds out whether this build passes the stack probe
  const spawn = () => {
    workers++;
    const rec = { id: workers, ready: false, dead: false, onReady: null, handler: null };
    rec.w = new Worker(fileURLToPath(import.meta.url), { workerData: { fuzzWorker: true, opts: { ...opts, caseList: [] }, module: sharedModule, moduleBytes, probeOk: probeOkSeen }, resourceLimits: { maxOldGenerationSizeMb: 8192 }, stderr: true });
    rec.w.stderr.on('data', () => {});
    rec.w.on('message', (m) => {
      if (m.type === 'ready') {
        rec.ready = true;
        probeOkSeen = m.probeOk;
        exportsSeen = exportsSeen ?? m.exports;
        baselineSeen = baselineSeen ?? m.baseline;
        rec.onReady?.();
      } else rec.handler?.(m);
    });
    rec.w.on('error', (e) => { rec.dead = true; rec.handler?.({ type: 'died', why: `worker died: ${messageOf(e)}` }); });
    rec.w.on('exit', (code) => { if (!rec.dead) { rec.dead = true; rec.handler?.({ type: 'died', why: `worker exited with code ${code}` }); } });
    return rec;
  };
  const kill = (rec) => { if (rec && !rec.dead) { rec.dead = true; rec.handler = null; rec.w.terminate(); } };

  const runRange = (range, { useSpare = true } = {}) => new Promise((resolve, reject) => {
    let next = 0; // index of the next case to run
    const ks = range.list ?? null;
    const end = ks ? ks.length : range.to - range.from + 1;
    const kAt = (i) => (ks ? ks[i] : range.from + i);
    let active = null;
    let spare = null;
    let timer = null;
    let current = null; // case number being run
    const finish = (err) => { clearTimeout(timer); kill(active); kill(spare); active = spare = null; if (err) reject(err); else resolve(); };
    const arm = (ms, what) => { clearTimeout(timer); timer = setTimeout(() => onTimeout(what), ms); };
    const failCase = (k, why) => {
      let c;
      try { c = makeCase(opts, k); } catch { c = { target: 'App', mode: '?', describe: () => '?' }; }
      range.onCase({ type: 'case', k, target: c.target, mode: c.mode, cls: 'trap', ms: 0, restart: true, desc: c.describe(), calls: [{ i: 0, label: 'worker', cls: 'trap', message: why }] });
    };
    const onTimeout = (what) => {
      if (what === 'start') { finish(new Error(`the worker did not load the package within 60 s (${opts.pkg})`)); return; }
      const k = current ?? kAt(next);
      range.onHang(k, `case ran past ${opts.timeout} s`);
      next = (ks ? next : k - range.from) + 1;
      if (ks) next = ks.indexOf(k) + 1;
      current = null;
      kill(active);
      active = null;
      startNext();
    };
    const startNext = () => {
      clearTimeout(timer);
      if (next >= end) { finish(); return; }
      active = spare && !spare.dead ? spare : (kill(spare), spawn());
      spare = useSpare && end - next > 1 ? spawn() : null;
      const me = active;
      me.handler = (m) => {
        if (me !== active) return;
        if (m.type === 'fatal') finish(new Error(m.message));
        else if (m.type === 'begin') { current = m.k; arm(opts.timeout * 1000, 'case'); }
        else if (m.type === 'mem') memSamples.push({ worker: me.id, ...m });
        else if (m.type === 'case') {
          current = null;
          range.onCase(m);
          next = ks ? ks.indexOf(m.k) + 1 : m.k - range.from + 1;
          if (m.restart) { kill(me); active = null; startNext(); }
          else arm(opts.timeout * 1000, 'case');
        } else if (m.type === 'done') {
          memSamples.push({ worker: me.id, end: true, k: kAt(end - 1), rss: m.rss, wasm: m.wasm });
          next = end;
          finish();
        } else if (m.type === 'died') {
          const k = current ?? kAt(next);
          failCase(k, m.why);
          next = ks ? ks.indexOf(k) + 1 : k - range.from + 1;
          current = null;
          active = null;
          startNext();
        }
      };
      const go = () => {
        arm(opts.timeout * 1000, 'case');
        me.w.postMessage(ks ? { list: ks.slice(next) } : { from: kAt(next), to: range.to });
      };
      if (me.ready) go();
      else { me.onReady = go; arm(60000, 'start'); }
      if (me.dead) me.handler({ type: 'died', why: 'worker died before it started' });
    };
    startNext();
  });

  await runRange({ from: first, to: last, list, onCase: record, onHang: recordHang });
  const elapsed = (performance.now() - started) / 1000;

  // Rerun the first case of each trap / bad-result kind alone, on a fresh instance.
  if (opts.rerun && !list) {
    const todo = [...kinds.values()].filter((kd) => kd.cls !== 'hang').slice(0, 40);
    for (const kd of todo) {
      let seen = null;
      await runRange({ list: [kd.first.k], onCase: (m) => { seen = m; }, onHang: () => { seen = { cls: 'hang', calls: [] }; } }, { useSpare: false });
      const same = seen && seen.calls.some((c) => c.cls === kd.cls && normalise(c.message) === normalise(kd.message));
      kd.rerun = seen ? (same ? 'yes' : `no (alone: ${seen.cls}${seen.calls.find((c) => c.cls === seen.cls)?.message ? `: ${seen.calls.find((c) => c.cls === seen.cls).message.slice(0, 120)}` : ''})`) : 'not run';
    }
  }

  report(opts, { stats, kinds, memSamples, elapsed, workers, exportsSeen, baselineSeen, total: done });
}

function printCaseDetail(m, opts) {
  DESCRIBE.full = !!opts.full;
  console.log(`case ${m.k} (${m.target}, ${m.mode}${m.heavy ? ', heavy' : ''}): ${CLASS_LABEL[m.cls] ?? m.cls} in ${m.ms.toFixed(1)} ms`);
  const c = makeCase(opts, m.k);
  c.steps.forEach((s, i) => {
    const rec = m.calls.find((x) => x.i === i);
    const d = describeStep(s);
    console.log(`  [${i}] ${d.length > 1500 && !DESCRIBE.full ? `${d.slice(0, 1500)}…` : d}\n      → ${rec ? `${CLASS_LABEL[rec.cls] ?? rec.cls}${rec.message ? `: ${rec.message}` : ''}${rec.note ? ` [${rec.note}]` : ''}` : 'not run'}`);
  });
}

function pad(s, n) { s = String(s); return s.length >= n ? s : s + ' '.repeat(n - s.length); }
function lpad(s, n) { s = String(s); return s.length >= n ? s : ' '.repeat(n - s.length) + s; }

function report(opts, { stats, kinds, memSamples, elapsed, workers, exportsSeen, baselineSeen, total }) {
  const out = [];
  const p = (s = '') => out.push(s);
  p();
  p(`exports: ${(exportsSeen ?? []).join(', ')}${exportsSeen?.includes('hasPanicked') ? '' : ' (no hasPanicked)'}`);
  if (baselineSeen) p(`canary: runScenario({preset: "paper-seq1"}) identified ${baselineSeen.identified}, fingerprint ${describe(baselineSeen.fingerprint)}`);
  p();
  p('outcomes per call (App and MonteCarlo cases make several calls; "cases" counts each case once, by its worst call)');
  const head = `${pad('target', 15)}${lpad('cases', 7)}${lpad('calls', 8)}${lpad('result', 8)}${lpad('error', 8)}${lpad('trap', 6)}${lpad('hang', 6)}${lpad('bad', 6)}${lpad('skip', 6)}${lpad('err-on-valid', 14)}${lpad('ms/case', 9)}`;
  p(head);
  p('-'.repeat(head.length));
  const tot = { cases: 0, calls: 0, ms: 0, counts: Object.fromEntries([...CLASSES, 'skipped'].map((c) => [c, 0])), eov: 0 };
  for (const [name, st] of Object.entries(stats)) {
    if (!st.cases) continue;
    p(`${pad(name, 15)}${lpad(st.cases, 7)}${lpad(st.calls, 8)}${lpad(st.counts.result, 8)}${lpad(st.counts.error, 8)}${lpad(st.counts.trap, 6)}${lpad(st.counts.hang, 6)}${lpad(st.counts.bad, 6)}${lpad(st.counts.skipped, 6)}${lpad(st.errOnValidCount, 14)}${lpad((st.ms / st.cases).toFixed(2), 9)}`);
    tot.cases += st.cases; tot.calls += st.calls; tot.ms += st.ms; tot.eov += st.errOnValidCount;
    for (const c of [...CLASSES, 'skipped']) tot.counts[c] += st.counts[c];
  }
  p('-'.repeat(head.length));
  p(`${pad('total', 15)}${lpad(tot.cases, 7)}${lpad(tot.calls, 8)}${lpad(tot.counts.result, 8)}${lpad(tot.counts.error, 8)}${lpad(tot.counts.trap, 6)}${lpad(tot.counts.hang, 6)}${lpad(tot.counts.bad, 6)}${lpad(tot.counts.skipped, 6)}${lpad(tot.eov, 14)}${lpad((tot.ms / Math.max(1, tot.cases)).toFixed(2), 9)}`);
  p();
  const repro = (k) => `node tests/fuzz/fuzz.mjs --seed ${opts.seed}${opts.light ? ' --light' : ''}${opts.heavyRate !== 1 / 8000 ? ` --heavy-rate ${opts.heavyRate}` : ''}${opts.only ? ` --only ${opts.only.join(',')}` : ''}${opts.timeout !== 20 ? ` --timeout ${opts.timeout}` : ''} --case ${k}${opts.pkgGiven ? ` --pkg ${opts.pkg}` : ''}`;
  const clip = (s, n = 700) => (s && s.length > n ? `${s.slice(0, n)}…` : s ?? '');
  if (kinds.size) {
    p(`distinct failure kinds (${kinds.size}): target | class | call | message — count, first case, reproduces alone on a fresh instance`);
    const sorted = [...kinds.values()].sort((a, b) => b.count - a.count);
    for (const kd of sorted) {
      p(`  ${kd.target} | ${CLASS_LABEL[kd.cls]} | ${kd.call} | ${clip(kd.message, 300)}`);
      p(`      ${kd.count}×, first case ${kd.first.k}${kd.rerun ? `, alone: ${kd.rerun}` : ''}; ${repro(kd.first.k)}`);
      p(`      input: ${clip(kd.first.desc)}`);
    }
    p();
  }
  for (const [name, st] of Object.entries(stats)) {
    if (!st.cases) continue;
    const lines = [];
    for (const cls of ['trap', 'hang', 'bad']) {
      for (const ex of st.examples[cls]) lines.push(`    ${CLASS_LABEL[cls]}, case ${ex.k}${ex.call ? ` at ${ex.call}` : ''}: ${clip(ex.message, 300)}\n      input: ${clip(ex.desc)}`);
    }
    if (st.errOnValid.length) {
      lines.push(`    errors on inputs the generator meant as valid (${st.errOnValidCount}; informational):`);
      for (const ex of st.errOnValid) lines.push(`      case ${ex.k}: ${clip(ex.message, 300)}\n        input: ${clip(ex.desc, 500)}`);
    }
    if (st.notes.size) {
      lines.push('    notable errors (informational):');
      for (const [note, n] of st.notes) lines.push(`      ${note}: ${n.count}×, e.g. case ${n.k}: ${clip(n.message, 200)}\n        input: ${clip(n.desc, 400)}`);
    }
    if (st.slow.length) {
      lines.push(`    slow cases (> ${opts.slow} s): ${st.slow.length}`);
      for (const s of st.slow.slice(0, 3)) lines.push(`      case ${s.k} (${s.mode}) ${(s.ms / 1000).toFixed(1)} s: ${clip(s.desc, 200)}`);
    }
    lines.push(`    distinct error messages: ${st.errorKinds.size}${st.errorKinds.size ? `; most common: ${[...st.errorKinds.entries()].sort((a, b) => b[1].count - a[1].count).slice(0, 3).map(([, e]) => `${e.count}× ${JSON.stringify(clip(e.example, 90))}`).join('; ')}` : ''}`);
    p(`${name}:`);
    for (const l of lines) p(l);
  }
  p();
  // memory
  const mb = (b) => (b / 2 ** 20).toFixed(1);
  const samples = memSamples.filter((m) => m.rss);
  if (samples.length) {
    const byWorker = new Map();
    for (const m of samples) { const a = byWorker.get(m.worker) ?? []; a.push(m); byWorker.set(m.worker, a); }
    let longest = null;
    for (const a of byWorker.values()) {
      a.sort((x, y) => x.k - y.k);
      if (!longest || a[a.length - 1].k - a[0].k > longest[longest.length - 1].k - longest[0].k) longest = a;
    }
    const wasmAll = samples.map((m) => m.wasm).filter((x) => x != null);
    const peakRss = Math.max(...samples.map((m) => m.rss));
    p(`memory (sampled when a worker starts and after every 1000 cases it runs; rss is the whole process, parent and spare worker included):`);
    p(`  rss: first ${mb(samples[0].rss)} MB, last ${mb(samples[samples.length - 1].rss)} MB, peak ${mb(peakRss)} MB; ${workers} worker(s) started`);
    if (wasmAll.length) p(`  wasm linear memory: ${mb(Math.min(...wasmAll))} MB on a fresh instance, at most ${mb(Math.max(...wasmAll))} MB in any worker`);
    if (!longest || longest[longest.length - 1].k - longest[0].k < 1000) {
      p(`  no worker ran 1000 cases (each trap starts a fresh one), so there is no growth to report; run a target that rarely traps (--only …) or --reuse-worker for a trend`);
    } else {
      const a = longest[0], b = longest[longest.length - 1];
      const per = 1000 / (b.k - a.k);
      if (longest.length > 2) {
        const c = longest[1];
        const per2 = 1000 / Math.max(1, b.k - c.k);
        if (b.k > c.k) p(`  after its first 1000 cases (one-off growth excluded): wasm ${c.wasm != null ? `${mb(c.wasm)} → ${mb(b.wasm)} MB (${((b.wasm - c.wasm) / 2 ** 20 * per2).toFixed(2)} MB per 1000 cases)` : 'n/a'}, rss ${mb(c.rss)} → ${mb(b.rss)} MB (${((b.rss - c.rss) / 2 ** 20 * per2).toFixed(2)} MB per 1000 cases)`);
      }
      p(`  longest-lived worker, cases ${a.k}..${b.k}: wasm ${a.wasm != null ? `${mb(a.wasm)} → ${mb(b.wasm)} MB (${((b.wasm - a.wasm) / 2 ** 20 * per).toFixed(2)} MB per 1000 cases)` : 'n/a'}, rss ${mb(a.rss)} → ${mb(b.rss)} MB (${((b.rss - a.rss) / 2 ** 20 * per).toFixed(2)} MB per 1000 cases)`);
      p(`  its samples (case:wasm MB/rss MB): ${longest.slice(0, 24).map((m) => `${m.k}:${m.wasm != null ? mb(m.wasm) : '?'}/${mb(m.rss)}`).join(' ')}${longest.length > 24 ? ' …' : ''}`);
    }
  }
  p(`time: ${elapsed.toFixed(1)} s for ${total} cases, ${(elapsed / Math.max(1, total) * 1000).toFixed(2)} s per 1000 cases`);
  const failing = tot.counts.trap + tot.counts.hang + tot.counts.bad;
  p(failing ? `FAIL: ${tot.counts.trap} trap(s), ${tot.counts.hang} hang(s), ${tot.counts.bad} bad result(s) — exit 1` : 'OK: no trap, hang or bad result — exit 0');
  console.log(out.join('\n'));
  if (opts.json) {
    const plain = {
      seed: opts.seed, pkg: opts.pkg, elapsed, total, workers, exports: exportsSeen,
      targets: Object.fromEntries(Object.entries(stats).map(([n, st]) => [n, { ...st, errorKinds: Object.fromEntries(st.errorKinds), notes: Object.fromEntries(st.notes) }])),
      kinds: [...kinds.values()], memory: memSamples,
    };
    fs.writeFileSync(opts.json, JSON.stringify(plain, null, 1));
  }
  process.exitCode = failing ? 1 : 0;
}

// ---------------------------------------------------------------- entry

const isEntry = process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url);
if (isMainThread && isEntry) {
  let opts;
  try {
    const argv = process.argv.slice(2);
    opts = parseArgs(argv);
    opts.pkgGiven = argv.includes('--pkg');
    opts.verbose = false;
  } catch (e) {
    console.error(e.message);
    process.exit(2);
  }
  if (!fs.existsSync(path.join(opts.pkg, 'contact_ekf.js'))) {
    console.error(`no package at ${opts.pkg} (contact_ekf.js missing); build it with make pkg-node or pass --pkg DIR`);
    process.exit(2);
  }
  parentMain(opts).catch((e) => {
    console.error(`fuzz: ${e.stack ?? e}`);
    process.exit(2);
  });
} else if (!isMainThread && workerData?.fuzzWorker) {
  workerMain();
}

export { Rng, jacobiEigenvalues, covarianceProblem, describe, makeCase, makeRunner };
