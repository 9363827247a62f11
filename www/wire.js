// Every listener of the page, registered in one place once the app is
// ready: the buttons and keys call the named actions (actions.js); the
// panels' own inputs call their panel's functions.
import { actions, showGhost, showView } from './actions.js';
import { $ } from './dom.js';
import { fitCanvases } from './draw.js';
import { showError } from './errors.js';
import { wireGlossary } from './glossary.js';
import { shortcutFor, shortcutsChanged } from './keys.js';
import { FILES, exportFile, savePngs } from './panels/exports.js';
import { choosePair, dragEnd, dragMove, dragStart, orbitKey } from './panels/heat.js';
import { importFiles, remapColumns, runImported } from './panels/import.js';
import { follow, scrubTo, updateInside } from './panels/inside.js';
import { cancelMonteCarlo, exportMonteCarlo, runMonteCarlo, showHistogram } from './panels/montecarlo.js';
import { applySetting, isSetting } from './panels/settings.js';
import { openLink, share } from './panels/share.js';
import { setSpeed, startScenario } from './player.js';
import { autoChanged, back as lessonBack, lessonKey, next as lessonNext, reveal, startLesson } from './panels/lesson.js';
import { challengeNew, challengeNext, showScreen } from './screens.js';

/** The buttons that make an action, by id. */
const BUTTONS = {
  next: 'next', 'move-combined': 'combined', undo: 'undo', play: 'play', step: 'step', back: 'back',
  'preset-seq1': 'seq1', 'preset-seq2': 'seq2', 'preset-experiment': 'experiment', randomise: 'randomise',
  reset: 'reset', 'reset-all': 'resetAll', 'help-open': 'help', 'paper-open': 'paper', 'paper-notes': 'paper', projector: 'projector',
  'glossary-open': 'glossary', 'notes-open': 'notes',
  'text-smaller': 'smaller', 'text-larger': 'larger', fullscreen: 'fullscreen', 'inside-open': 'inside',
  race: 'race', 'per-contact': 'perContact', 'figure-prev': 'figurePrev', 'figure-next': 'figureNext', 'figure-png': 'figurePng',
};

/** The shortcuts of the Lesson (which the presenter's keys drive) and of
 *  the Challenge (the moves chosen by hand); the Lab has them all. */
const SCREEN_ACTIONS = {
  lesson: ['projector', 'larger', 'smaller', 'fullscreen', 'help', 'glossary', 'view', 'ghost'],
  challenge: ['projector', 'larger', 'smaller', 'fullscreen', 'help', 'glossary', 'view', 'ghost', 'turn', 'tilt', 'reverse', 'undo', 'play', 'faster', 'slower'],
};
const screenAllows = (action) => SCREEN_ACTIONS[document.documentElement.dataset.screen]?.includes(action) ?? true;

/** Register every listener on the page for the state `s`. */
export function wire(s) {
  const named = actions(s);
  /** A person's action: the last action's error goes. */
  const act = (action) => {
    showError('');
    named[action]();
  };
  for (const [id, action] of Object.entries(BUTTONS)) $(id).addEventListener('click', () => act(action));
  // The move buttons and the views' buttons, built from the catalogue.
  $('moves').addEventListener('click', (event) => {
    const b = event.target.closest('button.move');
    if (b && !b.disabled) act(b.dataset.move);
  });
  $('views').addEventListener('click', (event) => {
    const b = event.target.closest('button[data-view]');
    if (b) showView(s, b.dataset.view);
  });
  $('pair').addEventListener('change', () => choosePair(s));
  $('ghost').addEventListener('change', () => showGhost(s));
  $('speed').addEventListener('input', () => setSpeed(s, Number($('speed').value)));

  // The ellipsoid turns with a drag or the arrow keys.
  const heat = s.canvases.heatmap;
  heat.addEventListener('pointerdown', (event) => dragStart(s, event));
  heat.addEventListener('pointermove', (event) => dragMove(s, event));
  heat.addEventListener('pointerup', () => dragEnd(s));
  heat.addEventListener('pointercancel', () => dragEnd(s));
  heat.addEventListener('keydown', (event) => orbitKey(s, event));

  $('inside-si').addEventListener('change', () => updateInside(s));
  $('inside-matrices').parentElement.addEventListener('toggle', () => updateInside(s));
  $('scrub').addEventListener('input', () => scrubTo(s));
  $('follow').addEventListener('click', () => follow(s));

  document.addEventListener('change', (event) => {
    if (isSetting(event.target) && applySetting(s, event.target)) startScenario(s);
  });
  $('settings').addEventListener('submit', (event) => event.preventDefault());

  // The skip link moves the focus to the controls, already on the first
  // screen: no scroll, and no fragment for the link reader to take for a run.
  $('skip').addEventListener('click', (event) => {
    event.preventDefault();
    $('controls').focus();
  });
  $('shortcuts').addEventListener('change', shortcutsChanged);
  wireGlossary();
  document.addEventListener('pointerdown', () => { s.keyboardFocus = false; }, true);
  for (const name of ['lesson', 'challenge', 'lab']) $(`screen-${name}`).addEventListener('click', () => { showError(''); showScreen(s, name); });
  $('lesson-next').addEventListener('click', () => { showError(''); lessonNext(s); });
  $('lesson-prev').addEventListener('click', () => { showError(''); lessonBack(s); });
  $('lesson-predict').addEventListener('submit', (event) => { event.preventDefault(); showError(''); reveal(s); });
  $('lesson-source').addEventListener('change', () => { showError(''); startLesson(s); });
  $('lesson-auto').addEventListener('change', () => autoChanged(s));
  $('challenge-next').addEventListener('click', () => { showError(''); challengeNext(s); });
  $('challenge-new').addEventListener('click', () => { showError(''); challengeNew(s); });
  $('challenge-link').addEventListener('focus', () => $('challenge-link').select());

  document.addEventListener('keydown', (event) => {
    s.keyboardFocus = true;
    if (lessonKey(s, event)) {
      event.preventDefault();
      return;
    }
    const action = shortcutFor(event);
    if (!action || !screenAllows(action)) return;
    event.preventDefault();
    act(action);
  });
  // A list changed with the mouse lets the focus go, so that arrow keys do not
  // change it again by accident; one changed with keys keeps it, for more.
  document.addEventListener('change', (event) => {
    if (event.target.tagName === 'SELECT' && !s.keyboardFocus) event.target.blur();
  });

  $('mc-run').addEventListener('click', () => runMonteCarlo(s));
  for (const id of ['mc-runs', 'mc-workers']) {
    $(id).addEventListener('keydown', (event) => { if (event.key === 'Enter' && !$('mc-run').disabled) runMonteCarlo(s); });
  }
  $('mc-cancel').addEventListener('click', () => cancelMonteCarlo(s));
  $('mc-export').addEventListener('click', () => exportMonteCarlo(s));
  new ResizeObserver(() => showHistogram(s)).observe($('mc-histogram').parentElement);

  $('csv-files').addEventListener('change', (event) => {
    importFiles(s, [...event.target.files]);
    // The same files chosen again (after a unit is corrected) read again.
    event.target.value = '';
  });
  // A unit or a count changed: the files chosen are read again with it.
  for (const id of ['import-force-unit', 'import-torque-unit', 'import-counts-force', 'import-counts-torque']) {
    $(id).addEventListener('change', () => { if (s.imported.files.length > 0) importFiles(s, s.imported.files); });
  }
  $('drop').addEventListener('dragover', (event) => { event.preventDefault(); $('drop').dataset.over = 'true'; });
  $('drop').addEventListener('dragleave', () => { $('drop').dataset.over = 'false'; });
  $('drop').addEventListener('drop', (event) => {
    event.preventDefault();
    $('drop').dataset.over = 'false';
    importFiles(s, [...event.dataTransfer.files]);
  });
  $('import-run').addEventListener('click', () => runImported(s));
  $('import-remap').addEventListener('click', () => remapColumns(s));

  for (const [id, name, type, make] of FILES) {
    $(id).addEventListener('click', () => { showError(''); exportFile(s, name, type, make); });
  }
  $('export-png').addEventListener('click', () => { showError(''); savePngs(s); });
  $('share').addEventListener('click', () => share(s));
  // A link pasted into this tab changes only the fragment: open it too.
  window.addEventListener('hashchange', () => openLink(s));

  const resized = new ResizeObserver(() => fitCanvases(s));
  for (const c of Object.values(s.canvases)) resized.observe(c.parentElement);
}
