// The settings form, built from the catalogue: one labelled input per
// setting, its error beside it.
import { $, el } from '../dom.js';
import { checkBroken } from '../errors.js';
import { termLink } from '../glossary.js';

/** The glossary's entry for a setting's label, where it has one. */
const TERM = {
  strategy: 'strategy', seed: 'seed', tilt_deg: 'tilt', noise_force: 'noise', prior_angle_deg: 'prior',
  covariance_update: 'joseph', turn_map: 'turn-map', filter: 'ekf', r_mm: 'r-l',
};

export function buildSettings(s) {
  for (const setting of s.names.settings) {
    const unit = setting.unit ? ` (${setting.unit})` : '';
    // The full label names the input for screen readers; the short one is printed.
    const named = { name: setting.name, form: 'settings', 'aria-label': setting.short === setting.label ? null : setting.label + unit };
    const error = el('span', { class: 'error', role: 'alert' });
    const input = setting.kind === 'choice'
      ? el('select', named, ...setting.choices.map((c) => el('option', { value: c.name, title: c.description }, c.label)))
      : el('input', { ...named, inputmode: setting.kind === 'whole' ? 'numeric' : 'decimal', size: 5 });
    const field = el('label', {}, TERM[setting.name] ? termLink(TERM[setting.name], setting.short) : setting.short, `${unit} `, input, error);
    const home = setting.name === 'strategy' ? $('strategy-setting') : setting.group === 'setup' ? $('setup-settings') : $('settings');
    home.append(field);
  }
}

/** Every input of the settings form, wherever it sits on the page. */
const settingInputs = () => [...document.querySelectorAll('[form="settings"]')];

/** Whether `input` is one of the settings form's. */
export const isSetting = (input) => Boolean(input.name) && input.form === $('settings');

/** The form as the app's settings are, without errors. */
export function fillSettings(s) {
  const values = s.app.settings();
  for (const input of settingInputs()) {
    const value = values[input.name];
    input.value = value === null ? '' : value;
    input.disabled = value === null; // recorded data has no simulated noise or sample count
    input.removeAttribute('aria-invalid');
    input.parentElement.querySelector('.error').textContent = '';
  }
}

/** Hand the setting `input` holds to the app; whether it took it. An error
 *  goes beside the setting its path names. */
export function applySetting(s, input) {
  const error = input.parentElement.querySelector('.error');
  if (s.broken) return false;
  try {
    s.app.setSetting(input.name, input.value);
    error.textContent = '';
    input.removeAttribute('aria-invalid');
    return true;
  } catch (err) {
    if (checkBroken(s, err)) return false;
    const at = settingInputs().find((i) => i.name === err.path) ?? input;
    at.parentElement.querySelector('.error').textContent = err.message;
    at.setAttribute('aria-invalid', 'true');
    return false;
  }
}
