// The page's three screens: the Lesson (the scene, the states, P and a run
// told step by step: what a newcomer opens), the Challenge, and the Lab
// (everything: the race, Monte Carlo, Inside one sample, the 3-D view, the
// settings, the data). `?lesson`, `?challenge=SEED` and `?lab` open one; a
// shared run's link opens the Lab; else the screen chosen last, else the Lesson.
import { $, store, stored } from './dom.js';
import { fitCanvases } from './draw.js';
import { askedSeed, newChallenge, nextRound, showChallenge } from './panels/challenge.js';
import { goTo, startLesson } from './panels/lesson.js';
import { fillSettings } from './panels/settings.js';
import { startScenario } from './player.js';
import { refresh } from './refresh.js';

export const SCREENS = ['lesson', 'challenge', 'lab'];

/** The screen the address asks for, else the last one, else the Lesson. */
export function firstScreen() {
  const q = new URLSearchParams(location.search);
  if (q.has('challenge')) return 'challenge';
  if (q.has('lesson')) return 'lesson';
  if (q.has('lab') || location.hash.length > 1) return 'lab';
  return SCREENS.includes(stored('screen')) ? stored('screen') : 'lesson';
}

/** Show the screen `name`; the Lesson and the Challenge start when first shown. */
export function showScreen(s, name) {
  const from = document.documentElement.dataset.screen;
  if (from !== name) switchRun(s, from, name);
  document.documentElement.dataset.screen = name;
  for (const n of SCREENS) $(`screen-${n}`).setAttribute('aria-pressed', String(n === name));
  $('lesson').hidden = name !== 'lesson';
  $('challenge').hidden = name !== 'challenge';
  store('screen', name);
  // The Lab may have changed its run: the lesson is told again, at its step.
  if (name === 'lesson') {
    const at = s.lesson?.at ?? 1;
    if (startLesson(s) && at > 1) goTo(s, Math.min(at, s.lesson.steps.length));
  }
  if (name === 'challenge') {
    if (!s.challenge) playRound(s, newChallenge(s, askedSeed() ?? undefined));
    else showChallenge(s);
  }
  if (name !== 'lesson') clearTimeout(s.lessonTimer);
  fitCanvases(s);
}

/** Each screen its own run, so that none loses another's: the Lab's run is
 *  kept while the Lesson or the Challenge is shown; the Lesson tells a copy
 *  of the Lab's (its preset, or the Lab's run itself); the Challenge keeps
 *  its round from one visit to the next. */
function switchRun(s, from, name) {
  s.runs.lab ??= s.app;
  const leaving = s.app;
  s.app = name === 'lab' ? s.runs.lab : name === 'lesson' ? s.runs.lab.copy() : (s.runs.challenge ??= s.runs.lab.copy());
  if (s.app === leaving) return;
  // The Lesson's copy is told again from the Lab's at the next visit.
  if (from === 'lesson') leaving.free();
  Object.assign(s.player, { playing: false, anim: null, carry: 0, waitUntil: 0 });
  s.shownContacts = -1;
  fillSettings(s);
  refresh(s);
}

/** A challenge's round made: it plays its samples, and waits for the moves. */
export function playRound(s, made) {
  if (!made) return;
  startScenario(s);
  s.player.auto = false;
  showChallenge(s);
}

/** The Challenge's buttons: the next round, a new challenge. */
export const challengeNext = (s) => playRound(s, nextRound(s));
export const challengeNew = (s) => playRound(s, newChallenge(s));
