// Projector mode and the text size, kept across visits; `?projector` in the
// address turns projector mode on.
import { $, store, stored } from './dom.js';

const TEXT_STEPS = [0.85, 1, 1.15, 1.3, 1.5, 1.75, 2];

/** How much larger than on a 1920×1080 screen the page's text is (style.css's
 *  --base): 1 up to that size, 2 on a 4K wall. */
export const screenScale = () => Math.max(1, Math.min(innerWidth / 1920, innerHeight / 1080));

/** How the charts are drawn: device pixels, text and line sizes, colours.
 *  Projector text is 1.4× the normal, so the 13 px of a tick label becomes
 *  18 px; both grow by `big`, with the screen past 1920×1080 as the page's
 *  text does. */
export function look(s, scale = window.devicePixelRatio || 1, big = screenScale()) {
  const p = s.display.projector;
  return { scale, text: s.display.text * (p ? 1.4 : 1) * big, line: (p ? 1.8 : 1) * big, contrast: p };
}

/** `lk` with the scene's colours, from Rust's palette, for what the page draws itself. */
export const sceneLook = (s, lk) => ({ ...lk, palette: lk.contrast ? s.names.palettes.contrast : s.names.palettes.normal });

/** The display asked for in the address, else the one kept from the last visit. */
export function readDisplay(s) {
  const asked = new URLSearchParams(location.search).get('projector');
  s.display.projector = asked !== null ? asked !== '0' : stored('projector') === '1';
  s.display.text = TEXT_STEPS.includes(Number(stored('text'))) ? Number(stored('text')) : 1;
}

/** The page's colours, text size and display buttons as `s.display` says; kept for the next visit. */
export function applyDisplay(s) {
  const { projector, text } = s.display;
  document.documentElement.classList.toggle('projector', projector);
  document.documentElement.style.setProperty('--text-scale', String(text));
  $('projector').setAttribute('aria-pressed', String(projector));
  $('text-smaller').disabled = text <= TEXT_STEPS[0];
  $('text-larger').disabled = text >= TEXT_STEPS[TEXT_STEPS.length - 1];
  store('projector', projector ? '1' : '0');
  store('text', String(text));
}

/** The text size `by` steps larger (or smaller), within the steps. */
export function textSize(s, by) {
  const i = TEXT_STEPS.indexOf(s.display.text);
  s.display.text = TEXT_STEPS[Math.max(0, Math.min(TEXT_STEPS.length - 1, (i < 0 ? 1 : i) + by))];
}
