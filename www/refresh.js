// Every panel brought up to date with the app's state.
import { updateChallenge } from './panels/challenge.js';
import { shownView, updateFigures } from './panels/figures.js';
import { updateInside } from './panels/inside.js';
import { updateLog } from './panels/log.js';
import { updateRace } from './panels/race.js';
import { updateControls, updateDescriptions, updateStates, updateStatus } from './panels/status.js';

/** Read the app's state, show it, and mark every canvas for redrawing. */
export function refresh(s) {
  s.snap = s.app.state();
  s.shown = shownView(s);
  if (s.snap.contacts_done !== s.shownContacts) updateLog(s);
  updateStatus(s);
  updateStates(s);
  updateRace(s);
  updateControls(s);
  updateFigures(s);
  updateDescriptions(s);
  updateInside(s);
  updateChallenge(s);
  s.dirty.scene = s.dirty.traces = s.dirty.heat = true;
}
