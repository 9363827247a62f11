// The Lesson: a run told step by step (the set-up, each move, each contact,
// identified), each step's narration computed in Rust from the run's own
// numbers (App.lesson()). It waits for the presenter: →, PageDown or Space
// go on, ← or PageUp go back, only while the focus is on the page itself;
// it goes on by itself only when the presenter ticks "Go on by itself".
// Before a contact the class can tick the states they think it will
// determine; Reveal makes the contact and marks each guess.
import { $, el } from '../dom.js';
import { ghostPose, truthPose } from '../draw.js';
import { attempt, showError } from '../errors.js';
import { onPage } from '../keys.js';
import { animateMove } from '../player.js';
import { refresh } from '../refresh.js';

/** How long a step stays before the lesson goes on by itself, in milliseconds. */
const AUTO_MS = 9000;

/** Sequences the Lesson tells besides the paper's: a preset's truth with
 *  moves of their own. "each-move": one move for each thing to learn, the
 *  Tilt first, so that it separates y from z before the Turn's mirror can. */
const SEQUENCES = {
  'each-move': { preset: 'paper-seq1', strategy: 'scripted', moves: [{ tilt_deg: 26 }, 'turn', 'reverse'] },
};

/** Tell the lesson of `source` ("paper-seq1", "paper-seq2", "experiment",
 *  one of SEQUENCES, or "run": the app's own run, its moves so far and then
 *  its strategy's) from its first step. */
export function startLesson(s, source = $('lesson-source').value) {
  $('lesson-source').value = source;
  // "run" tells the Lab's run as it stands: a fresh copy of it.
  if (source === 'run' && s.runs.lab && s.app !== s.runs.lab) {
    s.app.free();
    s.app = s.runs.lab.copy();
  }
  const made = attempt(s, () => {
    if (SEQUENCES[source]) s.app.replay(SEQUENCES[source], []);
    else if (source !== 'run') s.app.loadPreset(source);
    return s.app.lesson();
  });
  if (!made.ok) return false;
  s.lesson = { steps: made.result.steps, at: 0, guesses: null, verdicts: [] };
  s.player.playing = false;
  s.player.auto = false;
  goTo(s, 1);
  return true;
}

/** Show step `n` (1-based), the run put where that step stands. */
export function goTo(s, n) {
  const { lesson } = s;
  if (!lesson || n < 1 || n > lesson.steps.length) return;
  const step = lesson.steps[n - 1];
  const forward = n === lesson.at + 1;
  const from = { truth: truthPose(s), ghost: ghostPose(s) };
  if (s.snap.contacts_done !== step.contacts || (step.contacts === 0 && s.snap.sample > 0) || s.snap.filtering !== (step.contacts === 0)) {
    if (!attempt(s, () => s.app.lessonAt(step.contacts)).ok) return;
    refresh(s);
    if (forward && step.contacts > 1) animateMove(s, from);
  }
  // The guesses of the step before are marked on the contact they were about.
  const guesses = forward && step.kind === 'contact' ? lesson.guesses : null;
  lesson.verdicts = guesses ? judge(lesson.steps[n - 2], guesses) : [];
  lesson.guesses = null;
  lesson.at = n;
  show(s);
  schedule(s);
}

/** Each state the class ticked or left, right or wrong, with the reason. */
function judge(before, guesses) {
  return before.predict.map((p) => {
    const said = guesses.has(p.key);
    return { ...p, said, right: said === p.determined };
  });
}

/** The step shown, its narration one element announced once. */
function show(s) {
  const { lesson } = s;
  const step = lesson.steps[lesson.at - 1];
  const total = lesson.steps.length;
  $('lesson-count').textContent = `Step ${step.number} of ${total}`;
  $('lesson-prev').disabled = step.number === 1;
  $('lesson-next').disabled = step.number === total;
  $('lesson-next').textContent = step.number === total ? 'The end' : 'Next →';
  $('lesson-live').replaceChildren(el('div', { class: 'lesson-step', dataset: { lessonStep: String(step.number) } },
    el('h3', {}, step.title), el('p', {}, step.text)));
  $('lesson-cite').textContent = `The paper: ${step.cite}`;

  const asking = step.kind === 'move' && step.predict.length > 0;
  $('lesson-predict').hidden = !asking;
  if (asking) {
    $('lesson-choices').replaceChildren(...step.predict.map((p) =>
      el('label', { class: 'check' }, el('input', { type: 'checkbox', value: p.key }), ` ${p.symbol}`)));
  }
  const verdicts = lesson.verdicts;
  $('lesson-verdicts').hidden = verdicts.length === 0;
  $('lesson-verdicts').replaceChildren(...verdicts.map((v) =>
    el('li', { dataset: { right: String(v.right) } },
      el('span', { class: 'mark' }, v.right ? '✓ ' : '✗ '),
      el('strong', {}, v.symbol), ` ${v.determined ? 'determined' : 'not determined'}`,
      ` (you said ${v.said ? 'it would be' : 'it would not be'}): ${v.reason}.`)));
  const right = verdicts.filter((v) => v.right).length;
  $('lesson-score').textContent = verdicts.length ? `${right} of ${verdicts.length} predictions right.` : '';
  showMatrix(s, step);
  for (const li of $('states').children) li.classList.toggle('named', step.states.includes(li.dataset.key));
}

/** P as the step reads it: σ on the diagonal, ρ off it, the entries the
 *  narration names marked. */
function showMatrix(s, step) {
  const symbols = s.names.states.map((st) => st.symbol);
  const units = s.names.states.map((st) => st.display_unit);
  const named = new Set(step.cells.flatMap((c) => [`${c.row},${c.col}`, `${c.col},${c.row}`]));
  $('lesson-matrix').replaceChildren(
    el('caption', {}, 'P: σ on the diagonal, ρ off it'),
    el('thead', {}, el('tr', {}, el('td', {}), ...symbols.map((sym, i) => el('th', { scope: 'col' }, `${sym} (${units[i]})`)))),
    el('tbody', {}, ...step.matrix.map((row, i) => el('tr', {}, el('th', { scope: 'row' }, symbols[i]),
      ...row.map((v, j) => el('td', { class: named.has(`${i},${j}`) ? 'named' : (i === j ? 'diagonal' : null) }, v))))));
}

/** The next step; from a question, the class's ticks go with it. */
export function next(s) {
  const { lesson } = s;
  if (!lesson) return;
  const step = lesson.steps[lesson.at - 1];
  if (step.kind === 'move' && !$('lesson-predict').hidden) {
    const ticked = [...$('lesson-choices').querySelectorAll('input:checked')].map((i) => i.value);
    lesson.guesses = ticked.length ? new Set(ticked) : null;
  }
  goTo(s, lesson.at + 1);
}

/** Reveal: the contact made, each prediction marked (none ticked: "none determined"). */
export function reveal(s) {
  const ticked = [...$('lesson-choices').querySelectorAll('input:checked')].map((i) => i.value);
  s.lesson.guesses = new Set(ticked);
  goTo(s, s.lesson.at + 1);
}

export function back(s) {
  if (s.lesson) goTo(s, s.lesson.at - 1);
}

/** The next step after a while, while the presenter has asked for it; a
 *  question waits for Reveal, so that the class has its time to answer. */
function schedule(s) {
  clearTimeout(s.lessonTimer);
  const on = $('lesson-auto').checked && s.lesson && s.lesson.at < s.lesson.steps.length;
  const asking = on && !$('lesson-predict').hidden;
  $('lesson-waits').hidden = !asking;
  if (!on || asking) return;
  s.lessonTimer = setTimeout(() => { if (document.documentElement.dataset.screen === 'lesson') next(s); }, AUTO_MS);
}

export const autoChanged = (s) => schedule(s);

/** A presenter's key on the Lesson: →, PageDown, Space on; ←, PageUp back;
 *  Home, End the first and last step. True when it was one. */
export function lessonKey(s, event) {
  if (document.documentElement.dataset.screen !== 'lesson' || !s.lesson) return false;
  if (event.ctrlKey || event.metaKey || event.altKey || document.querySelector('dialog[open]')) return false;
  // A clicker's PageDown and PageUp also work on a button or a box just
  // clicked (they have no use for them); the other keys only on the page itself.
  const clicker = (event.key === 'PageDown' || event.key === 'PageUp')
    && (['BUTTON', 'SUMMARY', 'A'].includes(event.target.tagName) || event.target.type === 'checkbox');
  if (!onPage(event.target) && !clicker) return false;
  const go = {
    ArrowRight: () => next(s), PageDown: () => next(s), ' ': () => next(s),
    ArrowLeft: () => back(s), PageUp: () => back(s),
    Home: () => goTo(s, 1), End: () => goTo(s, s.lesson.steps.length),
  }[event.key];
  if (!go) return false;
  showError('');
  go();
  return true;
}
