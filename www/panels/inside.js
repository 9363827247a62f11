// Inside one sample: the sample's equations with their numbers, from the
// app; it follows the sample being filtered, or shows the one the slider picks.
import { $, el } from '../dom.js';
import { attempt } from '../errors.js';
import { num } from '../format.js';

/** The samples made so far in each contact, and their sum: the slider's range. */
function scrubRange(s) {
  const made = s.app.samplesMade();
  return { made, total: made.reduce((a, b) => a + b, 0) };
}

/** The (contact, sample) at the slider's `position`. */
function atPosition(made, position) {
  let left = position;
  for (const [i, n] of made.entries()) {
    if (left <= n) return [i + 1, left];
    left -= n;
  }
  return [made.length, made.at(-1)];
}

/** The matrices of a sample, named, in the units on screen or SI. */
function insideMatrices(s, e, f, si) {
  const states = s.names.states.map((k) => k.symbol);
  const { channels } = s.names;
  const units = si ? 'SI' : 'N, °, mm';
  return [
    ['H = ∂h/∂x at x̂⁻', `N or N·m per ${units}`, channels, states, (c, i) => e.H[c][i] / f[i]],
    ['S = H P⁻ Hᵀ + R', 'N², (N·m)²', channels, channels, (a, b) => e.S[a][b]],
    ['K = P⁻ Hᵀ S⁻¹', `${units} per N or N·m`, states, channels, (i, c) => e.K[i][c] * f[i]],
    ['P⁻', `products of ${units}`, states, states, (i, j) => e.P_prior[i][j] * f[i] * f[j]],
    ['P⁺', `products of ${units}`, states, states, (i, j) => e.P_post[i][j] * f[i] * f[j]],
  ];
}

export function updateInside(s) {
  if (!s.inside.open) return;
  const { names, snap } = s;
  const { made, total } = scrubRange(s);
  const at = s.inside.at ?? atPosition(made, total);
  const shown = attempt(s, () => s.app.explain(at[0], at[1]));
  if (!shown.ok) return;
  const e = shown.result;
  const si = $('inside-si').checked;
  const f = names.states.map((k) => (si ? 1 : k.to_display));
  const unit = names.states.map((k) => (si ? k.si_unit : k.display_unit));
  const of = at[0] === snap.contact ? snap.samples : made[at[0] - 1];
  const title = `Contact ${e.contact} · sample ${e.sample} of ${of}`;
  $('scrub').max = String(Math.max(1, total));
  $('scrub').value = String(made.slice(0, at[0] - 1).reduce((a, b) => a + b, 0) + at[1]);
  $('scrub').setAttribute('aria-valuetext', title);
  $('follow').setAttribute('aria-pressed', String(s.inside.at === null));
  $('inside-title').textContent = `Inside one sample: ${title}${s.inside.at === null && snap.filtering ? ', next to filter' : ''}`;
  $('inside-form').textContent = e.update;
  $('inside-channels').tBodies[0].replaceChildren(...names.channels.map((c, i) =>
    el('tr', { dataset: { informs: String(e.H[i].some((v) => v !== 0)) } }, el('th', { scope: 'row' }, `${c} (${names.channel_units[i]})`),
      el('td', {}, num(e.z[i])), el('td', {}, num(e.h[i])), el('td', {}, num(e.innovation[i])), el('td', {}, num(e.S[i][i])))));
  $('inside-states').tBodies[0].replaceChildren(...names.states.map((k, i) => {
    const [sd0, sd1] = [Math.sqrt(Math.max(0, e.P_prior[i][i])), Math.sqrt(Math.max(0, e.P_post[i][i]))];
    const moved = e.x_post[i] - e.x_prior[i];
    return el('tr', {}, el('th', { scope: 'row' }, `${k.symbol} (${unit[i]})`), el('td', {}, `${num(e.x_prior[i] * f[i])} ±\u00a0${num(sd0 * f[i])}`),
      el('td', { class: 'moved', dataset: { big: String(sd0 > 0 && Math.abs(moved) >= 0.01 * sd0) } }, `${moved > 0 ? '+' : ''}${num(moved * f[i])}`),
      el('td', {}, `${num(e.x_post[i] * f[i])} ±\u00a0${num(sd1 * f[i])}`));
  }));
  // The run's NIS (the consistency line) is the informative channels' part alone.
  $('inside-nis').textContent = `NIS = νᵀ S⁻¹ ν = ${num(e.nis)} over all 6 channels, mean 6: the 3 zero rows of H add noise only; `
    + `${num(e.nis_informative)} of it on the 3 informative channels, mean 3, as the run's NIS counts.`;
  if ($('inside-matrices').parentElement.open) {
    $('inside-matrices').replaceChildren(...insideMatrices(s, e, f, si).flatMap(([name, units, rows, columns, value]) => [
      el('p', { class: 'matrix-name' }, `${name} (${units})`),
      el('div', { class: 'table-box', tabindex: 0, role: 'region', 'aria-label': name }, el('table', {},
        el('thead', {}, el('tr', {}, el('td', {}), ...columns.map((c) => el('th', { scope: 'col' }, c)))),
        el('tbody', {}, ...rows.map((r, i) => el('tr', {}, el('th', { scope: 'row' }, r), ...columns.map((_, j) => el('td', {}, num(value(i, j))))))))),
    ]));
  }
}

export function toggleInside(s) {
  s.inside.open = !s.inside.open;
  $('inside').hidden = !s.inside.open;
  $('inside-open').setAttribute('aria-pressed', String(s.inside.open));
  updateInside(s);
}

/** Show the sample the slider picks. */
export function scrubTo(s) {
  s.inside.at = atPosition(scrubRange(s).made, Number($('scrub').value));
  updateInside(s);
}

/** Follow the sample being filtered. */
export function follow(s) {
  s.inside.at = null;
  updateInside(s);
}
