// The race of the four filters on the same contacts and samples: the button
// and the legend of each filter's line and consistency.
import { $, el } from '../dom.js';
import { fixed } from '../format.js';

/** The filters, as the catalogue's Filter setting lists them. */
export const filterChoices = (s) => s.names.settings.find((x) => x.name === 'filter').choices;

/** Race the filters, or stop. */
export function toggleRace(s) {
  s.race.on = !s.race.on;
  s.app.setRace(s.race.on ? filterChoices(s).map((c) => c.name) : []);
}

/** A χ² check as the legend prints it: "3.01 ✓". */
const check = (c) => `${fixed(c.value, 2)} ${c.within ? '✓' : '✗'}`;

/** One filter's line, in its colour and dash. */
function line(colour, dash) {
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('viewBox', '0 0 40 8');
  svg.setAttribute('aria-hidden', 'true');
  const path = document.createElementNS('http://www.w3.org/2000/svg', 'line');
  for (const [k, v] of Object.entries({ x1: 0, y1: 4, x2: 40, y2: 4, stroke: colour, 'stroke-width': dash ? 2.5 : 3 })) path.setAttribute(k, v);
  if (dash) path.setAttribute('stroke-dasharray', dash.join(' '));
  svg.append(path);
  return svg;
}

/** The race's legend: each filter's line and its NIS (and NEES, with a
 *  truth); the 95% bands, the same for all of them, once at the end. */
export function updateRace(s) {
  const { race } = s.snap;
  $('race').setAttribute('aria-pressed', String(s.race.on));
  $('race-legend').hidden = !s.race.on;
  // The run's own NIS and NEES are the legend's first line while it races.
  $('consistency').hidden = s.race.on;
  if (!s.race.on) return;
  if (race.length === 0) { s.app.setRace(filterChoices(s).map((c) => c.name)); return; }
  const rows = race.map((r) => {
    const facts = r.stopped ? ['stopped'] : [r.nis ? check(r.nis) : '–', r.nees ? check(r.nees) : null];
    return el('li', { title: `${r.label}: ${r.stopped ?? `α ${r.alpha} ± ${r.alpha_sigma} ${s.names.states[1].display_unit}`}`, dataset: { filter: r.filter, consistent: String(!r.stopped && (!r.nis || r.nis.within) && (!r.nees || r.nees.within)) } },
      line(r.colour[s.display.projector ? 1 : 0], r.dash), el('strong', {}, r.short), ' ', facts.filter(Boolean).join(' · '));
  });
  // What the numbers are, and their 95% bands (the same samples, so the same for all).
  const own = race[0];
  const bands = own.nis ? ` (${fixed(own.nis.low, 2)}–${fixed(own.nis.high, 2)}${own.nees ? ` · ≤ ${fixed(own.nees.high, 2)}` : ''})` : ' after contact 1';
  rows.unshift(el('li', { class: 'bands' }, own.nees || !own.nis ? 'NIS · NEES' : 'NIS', el('span', { class: 'range' }, bands), ':'));
  const text = `${s.display.projector}|${rows.map((li) => li.textContent + li.title).join('|')}`;
  if ($('race-legend').dataset.text !== text) {
    $('race-legend').dataset.text = text;
    $('race-legend').title = rows[0].textContent;
    $('race-legend').replaceChildren(...rows);
  }
}
