// Playback: the frame loop filters samples at the speed chosen, animates a
// move, and lets a scripted run make its contacts by itself.
import { $ } from './dom.js';
import { drawFrame, ghostPose, truthPose } from './draw.js';
import { attempt } from './errors.js';
import { fillSettings } from './panels/settings.js';
import { updateControls } from './panels/status.js';
import { refresh } from './refresh.js';

/** How long a scripted run rests after a contact before the next, in
 *  milliseconds: time to read it, with or without motion. (The Lesson does
 *  not go on by itself at all.) */
const PAUSE_MS = 1500;

/** How long a move swings over, in milliseconds; none where the reader asked
 *  for less motion, so that moves jump. */
function animationMs(s) {
  if (window.matchMedia('(prefers-reduced-motion: reduce)').matches) return 0;
  return Math.max(150, Math.min(900, 900 * 200 / s.player.speed));
}

/** Make the next contact: the strategy's choice, a move button's
 *  (`turn`, `tilt`, `reverse`), or the combined move chosen. */
export function makeContact(s, kind) {
  const from = { truth: truthPose(s), ghost: ghostPose(s) };
  const outcome = attempt(s, () => {
    if (kind === 'next') return s.app.nextContact();
    const option = kind === 'combined' ? s.snap.combined.find((c) => c.key === $('combined').value) : s.snap.moves.find((m) => m.key === kind);
    if (!option || option.change === null) return false;
    s.app.applyMove(option.change);
    return true;
  });
  refresh(s);
  if (outcome.ok && outcome.result) animateMove(s, from);
}

/** The scene swings from the poses `from` to the contact now made. */
export function animateMove(s, from) {
  const duration = animationMs(s);
  const { player } = s;
  player.anim = duration > 0 ? { from, start: performance.now(), duration, label: s.snap.doing ?? '' } : null;
  s.dirty.scene = true;
  player.carry = 0;
  player.waitUntil = 0;
}

/** After a new scenario: a scripted one plays through by itself. */
export function startScenario(s) {
  const { player } = s;
  player.playing = true;
  player.anim = null;
  player.carry = 0;
  player.waitUntil = 0;
  s.shownContacts = -1;
  fillSettings(s);
  refresh(s);
  player.auto = s.snap.auto_play;
}

/** The speed at the slider's position `v` (0 to 100): 10 to 5,000 samples a second. */
export function setSpeed(s, v) {
  s.player.speed = Math.round(10 * Math.pow(500, v / 100));
  $('speed-value').textContent = `${s.player.speed}/s`;
  $('speed').setAttribute('aria-valuetext', `${s.player.speed} samples per second`);
}

/** The slider moved `by` and the speed with it. */
export function setSpeedStep(s, by) {
  $('speed').value = String(Math.max(0, Math.min(100, Number($('speed').value) + by)));
  setSpeed(s, Number($('speed').value));
}

export function togglePlay(s) {
  s.player.playing = !s.player.playing;
  s.player.waitUntil = 0;
  updateControls(s);
}

/** Filter one sample, pausing. */
export function step(s) {
  if (!s.snap.filtering) return;
  s.player.playing = false;
  attempt(s, () => s.app.step(1));
  refresh(s);
}

/** Take back one sample (pausing), or the last contact: rebuilt from the seed and the moves. */
export function takeBack(s, what) {
  const { player, snap } = s;
  if (what === 'sample' ? !snap.can_step_back : !snap.can_undo) return;
  player.playing = what !== 'sample' && player.playing;
  player.anim = null;
  player.waitUntil = 0;
  player.auto = false;
  if (attempt(s, () => (what === 'sample' ? s.app.stepBack() : s.app.undoContact())).ok) refresh(s);
}

/** One frame: the samples due since the last, or the next contact of a
 *  scripted run once the last has settled; then what changed is drawn. */
function frame(s, now) {
  const t0 = performance.now();
  const { player } = s;
  const dt = player.last ? Math.min(0.1, (now - player.last) / 1000) : 0;
  player.last = now;
  if (player.anim) {
    s.dirty.scene = true;
  } else if (player.playing && s.snap.filtering) {
    player.carry += player.speed * dt;
    const n = Math.floor(player.carry);
    if (n > 0) {
      player.carry -= n;
      attempt(s, () => s.app.step(n));
      refresh(s);
    }
  } else if (player.playing && player.auto && s.snap.can_next) {
    if (!player.waitUntil) player.waitUntil = now + PAUSE_MS;
    else if (now >= player.waitUntil) makeContact(s, 'next');
  }
  drawFrame(s, now, t0);
  requestAnimationFrame((t) => frame(s, t));
}

/** Start the frame loop. */
export function startLoop(s) {
  requestAnimationFrame((t) => frame(s, t));
}
