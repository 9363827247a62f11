// The Challenge: identify a drawn truth in as few contacts as possible,
// choosing the moves oneself; each round is compared with the greedy
// strategy on the same truth and noise (App.greedyRound()), and the
// rounds add up to a score. `?challenge=SEED` gives a whole class the same
// rounds.
import { $, el } from '../dom.js';
import { attempt } from '../errors.js';
import { updateControls } from './status.js';

/** A challenge's seed from the address, or null. */
export function askedSeed() {
  const text = new URLSearchParams(location.search).get('challenge');
  const seed = Number(text);
  return text !== null && text !== '' && Number.isInteger(seed) && seed >= 0 && seed <= 0xffffffff ? seed : null;
}

/** A new challenge of `seed`, or of one drawn now; the app at its first
 *  round. The caller starts the scenario (player.js). */
export function newChallenge(s, seed = Math.floor(Math.random() * 1e6)) {
  s.challenge = { seed, round: 0, rounds: [], done: false };
  return startRound(s);
}

/** The app at the challenge's current round. */
export function startRound(s) {
  const c = s.challenge;
  if (!attempt(s, () => s.app.startChallenge(c.seed, c.round)).ok) return false;
  c.done = false;
  return true;
}

/** The app at the next round, once this one is over. */
export function nextRound(s) {
  if (!s.challenge?.done) return false;
  s.challenge.round += 1;
  return startRound(s);
}

/** The link that gives others this challenge. */
export function challengeLink(s) {
  return `${location.origin}${location.pathname}?challenge=${s.challenge.seed}`;
}

/** After every change of the run: a round that is over is scored, once. */
export function updateChallenge(s) {
  const c = s.challenge;
  if (!c || c.done || document.documentElement.dataset.screen !== 'challenge' || s.snap.filtering) return;
  const yours = s.snap.contacts_done;
  const over = s.snap.identified || !s.snap.moves.some((m) => m.change !== null);
  if (!over || yours === 0) return;
  const greedy = attempt(s, () => s.app.greedyRound());
  if (!greedy.ok) return;
  c.done = true;
  c.rounds.push({ round: c.round + 1, yours: s.snap.identified ? yours : null, greedy: greedy.result.contacts, greedyMoves: greedy.result.moves });
  updateControls(s);
  showChallenge(s);
}

/** The task, the round's result and the score. */
export function showChallenge(s) {
  const c = s.challenge;
  if (!c) return;
  $('challenge-round').textContent = `Challenge ${c.seed} · round ${c.round + 1}`;
  $('challenge-next').disabled = !c.done;
  $('challenge-link').value = challengeLink(s);
  const last = c.done ? c.rounds[c.rounds.length - 1] : null;
  let result = '';
  if (last) {
    const moves = last.greedyMoves.length ? `, moving ${last.greedyMoves.join(', then ')}` : '';
    const greedy = (last.greedy === null ? 'the greedy strategy does not identify it within the contact limit' : `the greedy strategy needs ${last.greedy}`) + moves;
    if (last.yours === null) result = `Round ${last.round}: the contacts ran out before every state was determined; ${greedy}.`;
    else {
      const verdict = last.greedy === null || last.yours < last.greedy ? 'You beat it.' : last.yours === last.greedy ? 'You matched it.' : `It needs ${last.yours - last.greedy} fewer.`;
      result = `Round ${last.round}: you identified it in ${last.yours} contacts; ${greedy}. ${verdict}`;
    }
  }
  $('challenge-result').textContent = result;
  $('challenge-task').hidden = Boolean(last);
  const scored = c.rounds.filter((r) => r.yours !== null && r.greedy !== null);
  const matched = c.rounds.filter((r) => r.yours !== null && (r.greedy === null || r.yours <= r.greedy)).length;
  $('challenge-score').hidden = c.rounds.length === 0;
  $('challenge-score').replaceChildren(
    el('caption', {}, `Score: ${matched} of ${c.rounds.length} rounds matched or beaten` +
      (scored.length ? `; ${sum(scored, 'yours')} contacts against greedy's ${sum(scored, 'greedy')}` : '')),
    el('thead', {}, el('tr', {}, ...['round', 'you', 'greedy'].map((h) => el('th', { scope: 'col' }, h)))),
    el('tbody', {}, ...c.rounds.map((r) => el('tr', {}, el('td', {}, String(r.round)),
      el('td', {}, r.yours === null ? 'not identified' : String(r.yours)), el('td', {}, r.greedy === null ? '—' : String(r.greedy))))));
}

const sum = (rows, key) => rows.reduce((t, r) => t + r[key], 0);
