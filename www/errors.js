// What goes wrong is said on the page: an error under the status, or, when
// the WebAssembly module has trapped or panicked, that the page must reload.
import { hasPanicked, panicMessage } from '../pkg/contact_ekf.js';
import { $ } from './dom.js';

export function showError(message) {
  $('status-error').textContent = message;
}

/** Whether `err` (or an earlier fault) broke the module; the first time, say so. */
export function checkBroken(s, err) {
  if (s.broken || !(err instanceof WebAssembly.RuntimeError || hasPanicked())) return false;
  s.broken = true;
  const why = panicMessage() ?? (err && err.message) ?? 'a fault';
  showError(`The estimator stopped working (${why}). Please reload the page; the last link copied replays the run.`);
  document.body.dataset.broken = 'true';
  return true;
}

/** Run a call on the app; an error is shown and the app stays as it was.
 *  The message stays until the next action clears it. */
export function attempt(s, f) {
  if (s.broken) return { ok: false };
  try {
    return { ok: true, result: f() };
  } catch (err) {
    if (!checkBroken(s, err)) showError(err && err.message ? err.message : String(err));
    return { ok: false };
  }
}
