// The traces as the whole run or per contact, as the paper's figures show
// them: which contact is shown, and its name.
import { $ } from '../dom.js';
import { attempt } from '../errors.js';

/** The contact the per-contact view shows: the chosen one, else the current. */
export function shownFigure(s) {
  const n = s.snap ? Math.max(1, s.snap.contact) : 1;
  return Math.min(s.figure.contact ?? n, n);
}

/** The contact whose aftermath the whole screen shows while Per contact
 *  browses an earlier one; null: the run as it stands. */
export function browsed(s) {
  const k = shownFigure(s);
  return s.figure.per && s.snap && k < s.snap.contact ? k : null;
}

/** What the scene, the states strip, P and the consistency line show: the
 *  run as it stands, or right after the contact browsed (App.state(k)). */
export function shownView(s) {
  const k = browsed(s);
  if (k === null) return s.snap;
  const r = attempt(s, () => s.app.state(k));
  return r.ok ? r.result : s.snap;
}

/** "Fig. 7" while a preset plays the paper's sequence, else "Contact 3". */
export function figureName(s, k) {
  return k <= s.snap.figures_numbered ? `Fig. ${s.snap.first_figure + k - 1}` : `Contact ${k}`;
}

/** Whole run or per contact; the figure's place among the contacts. */
export function updateFigures(s) {
  $('per-contact').setAttribute('aria-pressed', String(s.figure.per));
  $('figure-nav').hidden = !s.figure.per;
  if (!s.figure.per || !s.snap) return;
  const k = shownFigure(s);
  const n = s.snap.contact;
  const text = `${figureName(s, k)} · ${k} of ${n}`;
  if ($('figure-which').textContent !== text) $('figure-which').textContent = text;
  $('figure-prev').disabled = k <= 1;
  $('figure-next').disabled = k >= n;
}

/** Show the contact `delta` before or after the one shown; the last follows the run.
 *  Whether the per-contact view is on, so that something changed. */
export function moveFigure(s, delta) {
  if (!s.figure.per) return false;
  const n = s.snap.contact;
  const k = Math.max(1, Math.min(n, shownFigure(s) + delta));
  s.figure.contact = k === n ? null : k;
  return true;
}

export function togglePerContact(s) {
  s.figure.per = !s.figure.per;
  s.figure.contact = null;
}
