// The status lines, the states strip, the move buttons and playback's state,
// and each canvas's description. Every word here comes from the app's
// snapshot; this only puts it on the page.
import { $, el } from '../dom.js';
import { define, tipFor } from '../glossary.js';
import { figureName, shownFigure } from './figures.js';
import { drawnHere } from './heat.js';

export function updateStatus(s) {
  const { snap } = s;
  $('status-main').textContent = snap.status.main;
  $('status-detail').textContent = snap.status.detail;
  $('status').dataset.identified = String(snap.identified);
  // Screen readers hear what a contact taught, once it is done, not every
  // sample's count while it is filtered.
  const news = snap.announcement;
  if (news !== null && $('announce').textContent !== news) $('announce').textContent = news;
}

/** What P says about each state and the NIS and NEES, of the run or of the
 *  contact browsed; the candidates of the run. */
export function updateStates(s) {
  const { snap, shown } = s;
  // A narrow strip breaks a value before its "±", never inside it.
  $('states').replaceChildren(...shown.states.map((row) =>
    el('li', { dataset: { status: row.standing, key: row.key } },
      el('span', { class: 'sym' }, row.symbol), ' ',
      el('span', { class: 'value' }, el('span', {}, row.estimate), ' ', el('span', {}, `± ${row.sigma} ${row.unit}`)), ' ',
      el('span', { class: 'status' }, row.label))));
  $('candidates').textContent = snap.candidates;
  // The run's NEES and NIS, a link to their entries in the glossary; its
  // tooltip gives the bounds.
  const c = shown.consistency;
  const line = $('consistency');
  line.hidden = !c;
  line.textContent = c ? c.text : '';
  if (c) tipFor(line, `${c.detail}. ${define('consistency')}`);
  line.dataset.consistent = String(c ? c.consistent : true);
}

/** The move buttons built from the catalogue. */
export function buildMoves(s) {
  $('moves').replaceChildren(...s.names.moves.map((m) =>
    el('button', { type: 'button', id: `move-${m.key}`, class: 'move', dataset: { move: m.key } }, m.label, el('span', { class: 'gain', 'aria-hidden': 'true' }))));
  $('combined').replaceChildren(...s.names.combined.map((c) => el('option', { value: c.key }, c.label)));
}

/** What each move would teach and whether it can be made; what playback can do. */
export function updateControls(s) {
  const { snap } = s;
  $('next').disabled = !snap.can_next;
  // A Challenge round scored takes no more moves: the next round does.
  const over = document.documentElement.dataset.screen === 'challenge' && Boolean(s.challenge?.done);
  for (const m of snap.moves) {
    const b = $(`move-${m.key}`);
    b.dataset.excites = String(m.excites);
    b.disabled = m.change === null || over;
    b.querySelector('.gain').textContent = m.gain;
    const why = snap.moves_note ? ` (${snap.moves_note})` : '';
    b.setAttribute('aria-description', m.description + why);
    b.title = `${m.description}${why} — key ${s.names.moves.find((n) => n.key === m.key).shortcut}`;
  }
  // The Challenge names a combined move without its predicted gain, as its buttons.
  const hints = document.documentElement.dataset.screen !== 'challenge';
  for (const option of $('combined').options) {
    const o = snap.combined.find((c) => c.key === option.value);
    option.textContent = hints ? o.label : s.names.combined.find((c) => c.key === o.key).label;
    option.disabled = o.change === null;
  }
  $('move-combined').disabled = snap.combined.every((c) => c.change === null) || over;
  $('moves-note').textContent = snap.moves_note ?? '';
  $('step').disabled = !snap.can_step;
  $('back').disabled = !snap.can_step_back;
  $('undo').disabled = !snap.can_undo || over;
  $('play').textContent = s.player.playing ? 'Pause' : 'Play';
}

/** Each canvas's description, kept current for screen readers. */
export function updateDescriptions(s) {
  const { descriptions } = s.shown;
  // The ellipse views describe themselves as they draw.
  const heat = drawnHere(s.view.heat) ? [] : [['heatmap', descriptions.heatmap[s.view.heat]]];
  const traces = s.figure.per ? `${figureName(s, shownFigure(s))}, on its own axes. ${descriptions.traces}` : descriptions.traces;
  for (const [id, text] of [['scene', descriptions.scene], ['traces', traces], ...heat]) {
    if (s.canvases[id].getAttribute('aria-label') !== text) s.canvases[id].setAttribute('aria-label', text);
  }
}
