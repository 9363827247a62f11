// The page's named actions, which its buttons and keys call (wire.js): each
// puts together the panels' and the player's functions on the state.
import { applyDisplay, textSize } from './display.js';
import { $ } from './dom.js';
import { fitCanvases } from './draw.js';
import { attempt, showError } from './errors.js';
import { openGlossary } from './glossary.js';
import { saveFigurePng } from './panels/exports.js';
import { moveFigure, togglePerContact } from './panels/figures.js';
import { drawnHere, nextView, setView } from './panels/heat.js';
import { toggleInside } from './panels/inside.js';
import { showHistogram } from './panels/montecarlo.js';
import { toggleRace, updateRace } from './panels/race.js';
import { updateDescriptions } from './panels/status.js';
import { makeContact, setSpeed, setSpeedStep, startScenario, step, takeBack, togglePlay } from './player.js';
import { refresh } from './refresh.js';

/** The heat panel in the view `name`, its canvas's description current. */
export function showView(s, name) {
  setView(s, name);
  if (s.snap && !drawnHere(name)) updateDescriptions(s);
}

/** The page in the display `s.display` says, every chart drawn again in it. */
export function redisplay(s) {
  applyDisplay(s);
  fitCanvases(s);
  showHistogram(s);
  if (s.snap) updateRace(s);
}

/** The estimated pose in the scene, or not, as its box says. */
export function showGhost(s) {
  s.view.ghost = $('ghost').checked;
  s.dirty.scene = true;
}

/** Back to the page as it opens: settings, strategy, seed, view, speed. */
function resetAll(s) {
  if (!attempt(s, () => s.app.resetAll()).ok) return;
  showView(s, s.names.views[0].name);
  $('speed').value = $('speed').defaultValue;
  setSpeed(s, Number($('speed').value));
  $('ghost').checked = true;
  s.view.ghost = true;
  startScenario(s);
}

async function fullscreen() {
  try {
    if (document.fullscreenElement) await document.exitFullscreen();
    else await document.documentElement.requestFullscreen();
  } catch (err) {
    showError(`Full screen is not available here (${err.message}).`);
  }
}

/** Every action by name, on the state `s`. */
export function actions(s) {
  /** A new scenario from the app's call `f`, unless it fails. */
  const anew = (f) => attempt(s, f).ok && startScenario(s);
  return {
    next: () => makeContact(s, 'next'),
    turn: () => makeContact(s, 'turn'),
    tilt: () => makeContact(s, 'tilt'),
    reverse: () => makeContact(s, 'reverse'),
    combined: () => makeContact(s, 'combined'),
    undo: () => takeBack(s, 'contact'),
    play: () => togglePlay(s),
    step: () => step(s),
    back: () => takeBack(s, 'sample'),
    seq1: () => anew(() => s.app.loadPreset('paper-seq1')),
    seq2: () => anew(() => s.app.loadPreset('paper-seq2')),
    experiment: () => anew(() => s.app.loadPreset('experiment')),
    randomise: () => anew(() => s.app.randomiseTruth()),
    reset: () => anew(() => s.app.reset()),
    resetAll: () => resetAll(s),
    help: () => ($('help').open ? $('help').close() : $('help').showModal()),
    paper: () => $('paper').showModal(),
    glossary: () => openGlossary(),
    notes: () => $('teacher-notes').showModal(),
    view: () => showView(s, nextView(s)),
    ghost: () => {
      $('ghost').checked = !$('ghost').checked;
      showGhost(s);
    },
    faster: () => setSpeedStep(s, 10),
    slower: () => setSpeedStep(s, -10),
    projector: () => {
      s.display.projector = !s.display.projector;
      redisplay(s);
    },
    larger: () => { textSize(s, 1); redisplay(s); },
    smaller: () => { textSize(s, -1); redisplay(s); },
    fullscreen,
    inside: () => { toggleInside(s); fitCanvases(s); },
    perContact: () => { togglePerContact(s); refresh(s); },
    race: () => { toggleRace(s); refresh(s); },
    figurePrev: () => moveFigure(s, -1) && refresh(s),
    figureNext: () => moveFigure(s, 1) && refresh(s),
    figurePng: () => saveFigurePng(s),
  };
}
