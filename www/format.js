// Numbers as the page prints them: every minus sign as people write it (−).

/** `text` with every hyphen-minus turned into a minus sign, the exponent's too. */
export const minus = (text) => text.replaceAll('-', '−');

/** `v` with `digits` decimals. */
export const fixed = (v, digits) => minus(v.toFixed(digits));

/** Four significant digits; below 0.001 or from 10,000 on, in e-notation. */
export function num(v) {
  const a = Math.abs(v);
  const text = v === 0 ? '0' : a >= 1e-3 && a < 1e4 ? v.toFixed(Math.max(0, Math.min(6, 3 - Math.floor(Math.log10(a))))) : v.toExponential(2);
  return minus(text);
}

/** `v` with `digits` decimals and its sign always shown: "+1.5", "−0.3". */
export const signed = (v, digits) => (v >= 0 ? `+${v.toFixed(digits)}` : fixed(v, digits));

/** "1,470 runs": a count and its noun. */
export const count = (n, one, many = `${one}s`) => `${n.toLocaleString('en')} ${n === 1 ? one : many}`;
