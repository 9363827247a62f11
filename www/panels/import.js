// Recorded wrenches imported from CSV files: the files read, a table of their
// contacts with the move before each, and the run of them.
import { parseWrenchCsv } from '../../pkg/contact_ekf.js';
import { $, el } from '../dom.js';
import { checkBroken } from '../errors.js';
import { startScenario } from '../player.js';

/** The move that came before contact `index + 1`, and its tilt. */
function moveSelect(s, index) {
  const options = [...s.names.moves, ...s.names.combined].map((m) => el('option', { value: m.key }, m.label));
  return [
    el('select', { dataset: { contact: index }, 'aria-label': `Move before contact ${index + 1}` }, ...options), ' ',
    el('input', { dataset: { tilt: index }, value: '26', inputmode: 'decimal', 'aria-label': `Tilt before contact ${index + 1} (degrees)` }), ' °',
  ];
}

function showImport(s) {
  const { contacts } = s.imported;
  const table = $('import-table');
  table.hidden = contacts.length === 0;
  $('import-run').hidden = contacts.length === 0;
  table.tBodies[0].replaceChildren(...contacts.map((c, i) => el('tr', {},
    el('td', {}, String(i + 1)), el('td', {}, String(c.rows.length)), el('td', {}, c.file),
    el('td', {}, ...(i === 0 ? ['first contact'] : moveSelect(s, i))))));
}

/** Read the chosen files in name order; one bad file refuses them all. */
export async function importFiles(s, files) {
  $('import-error').textContent = '';
  s.imported.contacts = [];
  showImport(s);
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, 'en', { numeric: true }));
  const contacts = [];
  for (const file of sorted) {
    const limit = s.names.limits.max_file_bytes;
    if (file.size > limit) {
      $('import-error').textContent = `${file.name}: the file is ${(file.size / 1048576).toFixed(1)} MB, more than the ${limit / 1048576} MB this tool reads`;
      return;
    }
    try {
      for (const rows of parseWrenchCsv(await file.text())) contacts.push({ rows, file: file.name });
    } catch (err) {
      $('import-error').textContent = `${file.name}: ${err.message}`;
      return;
    }
  }
  s.imported.contacts = contacts;
  showImport(s);
}

/** Run the imported contacts with the moves chosen between them. */
export function runImported(s) {
  const { names } = s;
  const moves = s.imported.contacts.slice(1).map((_, k) => {
    const i = k + 1;
    const key = document.querySelector(`select[data-contact="${i}"]`).value;
    const tilt = Number(document.querySelector(`input[data-tilt="${i}"]`).value);
    const keys = names.combined.find((c) => c.key === key)?.moves ?? [key];
    const change = keys.map((n) => (n === 'tilt' ? { tilt_deg: tilt } : n));
    return change.length === 1 ? change[0] : change;
  });
  const measurements = s.imported.contacts.map((c) => c.rows);
  try {
    s.app.loadRecorded({ measurements, moves });
    $('import-error').textContent = '';
    startScenario(s);
  } catch (err) {
    if (!checkBroken(s, err)) $('import-error').textContent = err.message;
  }
}
