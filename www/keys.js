// The single-key shortcuts: the table the key handler and the help dialog
// read, and which action a key press asks for.
import { $, el, store, stored } from './dom.js';

/** Every shortcut: its keys, its label in the help (null: listed with the
 *  one before), its action, and what it does. */
const SHORTCUTS = [
  [['n'], 'N', 'next', 'Next contact (the strategy picks)'],
  [['t'], 'T', 'turn', 'Turn 180°'],
  [['a'], 'A', 'tilt', 'Tilt α'],
  [['r'], 'R', 'reverse', 'Reverse sliding'],
  [['c'], 'C', 'combined', 'Make the combined move chosen'],
  [['u'], 'U', 'undo', 'Undo the last contact'],
  [[' '], 'Space', 'play', 'Pause / Play (when no control has the focus)'],
  [['s'], 'S', 'step', 'Step one sample'],
  [['b'], 'B', 'back', 'Back one sample'],
  [['+', '='], '+ / −', 'faster', 'Faster / slower'],
  [['-'], null, 'slower', null],
  [['1'], '1, 2, E', 'seq1', 'Paper sequence 1, 2, Experiment'],
  [['2'], null, 'seq2', null],
  [['e'], null, 'experiment', null],
  [['x'], 'X', 'randomise', 'Randomise truth'],
  [['0'], '0', 'reset', 'Reset: start again from the first contact'],
  [['v'], 'V', 'view', 'Next heatmap view'],
  [['g'], 'G', 'ghost', 'Show or hide the estimated pose'],
  [['p'], 'P', 'projector', 'Projector mode on or off'],
  [[']'], '[ / ]', 'larger', 'Smaller / larger text'],
  [['['], null, 'smaller', null],
  [['f'], 'F', 'fullscreen', 'Full screen'],
  [['i'], 'I', 'inside', 'Inside one sample: the equations with their numbers'],
  [['k'], 'K', 'race', 'Race the four filters on the same contacts and samples'],
  [['w'], 'W', 'perContact', 'Traces: the whole run, or each contact on its own axes (the paper\'s figures)'],
  [[','], ', / .', 'figurePrev', 'Per contact: the contact before / after'],
  [['.'], null, 'figureNext', null],
  [['d'], 'D', 'glossary', 'Glossary: every term the page uses, defined'],
  [['?'], '?', 'help', 'This help'],
];
const KEYS = Object.fromEntries(SHORTCUTS.flatMap(([ks, , action]) => ks.map((k) => [k, action])));

/** The help dialog's list of keys, and the shortcuts on or off as last chosen. */
export function buildHelp() {
  $('keys').replaceChildren(...SHORTCUTS.filter(([, label]) => label).flatMap(([, label, , what]) => [el('dt', {}, label), el('dd', {}, what)]));
  $('shortcuts').checked = stored('shortcuts') !== 'off';
  shortcutsChanged();
}

/** The shortcuts turned on or off: kept, and the list shown so. */
export function shortcutsChanged() {
  store('shortcuts', $('shortcuts').checked ? 'on' : 'off');
  $('keys').dataset.off = String(!$('shortcuts').checked);
}

/** Where a key belongs to the control that has the focus: text inputs,
 *  text areas and drop-downs keep every key (type-ahead, arrows, Space). */
function typing(target) {
  if (target.tagName === 'TEXTAREA' || target.tagName === 'SELECT' || target.isContentEditable) return true;
  return target.tagName === 'INPUT' && !['checkbox', 'radio', 'range', 'button', 'file'].includes(target.type);
}

/** Whether a key pressed on `target` is the page's, not a control's: the
 *  focus is on the page body (no control has it) or on a canvas. Keys that
 *  controls also use (Space, the arrows, Page Up and Down) are shortcuts
 *  only there, as the platform has it. */
export function onPage(target) {
  return !target || target === document.body || target === document.documentElement || target.tagName === 'CANVAS';
}

/** The action a key press asks for, or null. */
export function shortcutFor(event) {
  if (event.ctrlKey || event.metaKey || event.altKey || typing(event.target)) return null;
  if (!$('shortcuts').checked) return null;
  // In a dialog, only ? (to close the help) is a shortcut.
  if (document.querySelector('dialog[open]') && !($('help').open && event.key === '?')) return null;
  const action = KEYS[event.key.toLowerCase()];
  if (!action) return null;
  // Space presses the focused button, ticks the box, opens the summary.
  if (event.key === ' ' && !onPage(event.target)) return null;
  return action;
}
