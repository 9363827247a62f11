// Links to a run: #run=1&config=<JSON>&moves=<JSON>&hand=<JSON>, copied by
// the share button; opening one replays the run step for step.
import { $ } from '../dom.js';
import { showError } from '../errors.js';
import { startScenario } from '../player.js';

const LINK_VERSION = '1';

function linkFor(state) {
  const params = new URLSearchParams({
    run: LINK_VERSION, config: JSON.stringify(state.config), moves: JSON.stringify(state.moves), hand: JSON.stringify(state.by_hand),
  });
  return `${location.origin}${location.pathname}#${params}`;
}

/** The link to this run, in the address, the box and, where allowed, the clipboard. */
export async function share(s) {
  const state = s.app.linkState();
  const link = linkFor(state);
  history.replaceState(null, '', link);
  $('share-link').value = link;
  $('share-link').select();
  let copied = false;
  try {
    await navigator.clipboard.writeText(link);
    copied = true;
  } catch { /* the link stays selected for copying by hand */ }
  showError(state.recorded ? 'The link holds the settings and moves, not the recorded data: import the files again to replay it.' : '');
  $('status-detail').textContent = copied ? 'Link copied.' : 'Link ready: copy it from the box.';
}

/** Open the run a link describes; what cannot be read is said and ignored. */
export function openLink(s) {
  if (!location.hash) return;
  const params = new URLSearchParams(location.hash.slice(1));
  const fail = (why) => {
    showError(`The link was ignored (${why}); this is the default run.`);
    history.replaceState(null, '', location.pathname);
  };
  if (params.get('run') !== LINK_VERSION) return fail(params.has('run') ? `it was made by another version: run=${params.get('run')}` : 'it is not a link to a run');
  let config;
  let moves;
  let hand;
  try {
    config = JSON.parse(params.get('config') ?? '');
    moves = JSON.parse(params.get('moves') ?? '[]');
    hand = JSON.parse(params.get('hand') ?? '[]');
  } catch {
    return fail('its config or moves are not JSON');
  }
  try {
    s.app.replay(config, moves, hand);
  } catch (err) {
    return fail(err.message);
  }
  startScenario(s);
  s.player.auto = false;
}
