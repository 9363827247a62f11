// Recorded wrenches imported from a sensor's CSV logs: the files read (their
// units, counts and columns as the header says, or as the user maps them),
// a table of their contacts with the move before each, the tare and the
// gate, and the run of them.
import { importWrenchCsv, wrenchCsvHeader } from '../../pkg/contact_ekf.js';
import { $, el, store, stored } from '../dom.js';
import { checkBroken } from '../errors.js';
import { startScenario } from '../player.js';

/** The unit lists, from the importer's own table: SI first. */
export function fillImportUnits(s) {
  const fill = (id, units) => $(id).replaceChildren(
    ...units.map((u, i) => el('option', { value: i === 0 ? '' : u }, i === 0 ? `${u} (SI)` : u)));
  fill('import-force-unit', s.names.import_units.force);
  fill('import-torque-unit', s.names.import_units.torque);
}

/** The key a header's column map is kept under. */
const mapKey = (names) => `columns:${names.join('\u001f')}`;

/** The importer's options from the unit fields, with the column map kept
 *  for a header with these `names`. */
function importOptions(names) {
  const options = {};
  const text = (id) => $(id).value.trim();
  if (text('import-force-unit')) options.force_unit = text('import-force-unit');
  if (text('import-torque-unit')) options.torque_unit = text('import-torque-unit');
  if (text('import-counts-force')) options.counts_per_force = Number(text('import-counts-force'));
  if (text('import-counts-torque')) options.counts_per_torque = Number(text('import-counts-torque'));
  const kept = names && stored(mapKey(names));
  if (kept) {
    try { options.columns = JSON.parse(kept); } catch { /* a damaged entry: ask again */ }
  }
  return options;
}

/** Ask which of `header`'s columns is which; resolves with the map, or
 *  null when the user cancels. */
function askColumns(s, file, header, kept = {}) {
  const dialog = $('column-map');
  const roles = [...s.names.channels, 't', 'contact'];
  const label = (role) => (role === 't' ? 'time (optional)' : role === 'contact' ? 'contact (optional)' : role);
  $('column-map-why').textContent = header.unmatched.length > 0
    ? `${file}: the header on line ${header.line} does not name ${header.unmatched.join(', ')}. Choose the column that holds each.`
    : `${file}: the header on line ${header.line}. Choose the column that holds each.`;
  $('column-map-fields').replaceChildren(...roles.map((role) => el('label', {},
    label(role), ' ',
    el('select', { dataset: { role } }, el('option', { value: '' }, '—'),
      ...header.names.map((n) => el('option', { value: n, selected: (kept[role] ?? role) === n }, n))))));
  return new Promise((resolve) => {
    dialog.addEventListener('close', () => {
      if (dialog.returnValue !== 'use') return resolve(null);
      const columns = {};
      for (const select of dialog.querySelectorAll('select[data-role]')) {
        if (select.value) columns[select.dataset.role] = select.value;
      }
      store(mapKey(header.names), JSON.stringify(columns));
      resolve(columns);
    }, { once: true });
    dialog.returnValue = '';
    dialog.showModal();
  });
}

/** How a file was read, in a line: its header, what each column became. */
function readAs(file, read) {
  const columns = read.columns.filter((c) => c.role !== 'ignored').map((c) => {
    const unit = c.unit ? ` in ${c.unit}${c.assumed ? ' (assumed)' : ''}` : '';
    return c.name === c.role ? `${c.role}${unit}` : `${c.role} ← “${c.name}”${unit}`;
  });
  const ignored = read.columns.filter((c) => c.role === 'ignored').map((c) => `“${c.name}”`);
  const period = read.sample_period_s === null ? '' : `; a sample every ${+(read.sample_period_s * 1000).toPrecision(4)} ms`;
  return `${file}: header on line ${read.header_line}; ${columns.join(', ')}`
    + `${ignored.length ? `; left out ${ignored.join(', ')}` : ''}${period}.`;
}

/** The move that came before contact `index + 1`, and its tilt. */
function moveSelect(s, index) {
  const options = [...s.names.moves, ...s.names.combined].map((m) => el('option', { value: m.key }, m.label));
  return [
    el('select', { dataset: { contact: index }, 'aria-label': `Move before contact ${index + 1}` }, ...options), ' ',
    el('input', { dataset: { tilt: index }, value: '26', inputmode: 'decimal', 'aria-label': `Tilt before contact ${index + 1} (degrees)` }), ' °',
  ];
}

/** The moves and tilts chosen in the table, by contact. */
function chosenMoves() {
  const chosen = new Map();
  for (const select of document.querySelectorAll('#import-table select[data-contact]')) {
    const i = select.dataset.contact;
    chosen.set(i, { key: select.value, tilt: document.querySelector(`input[data-tilt="${i}"]`).value });
  }
  return chosen;
}

function showImport(s) {
  const { contacts, summary, remembered } = s.imported;
  const table = $('import-table');
  // The same files read again (a unit changed): the moves chosen stay.
  const chosen = chosenMoves();
  table.hidden = contacts.length === 0;
  $('import-run').hidden = contacts.length === 0;
  $('import-clean').hidden = contacts.length === 0;
  $('import-remap').hidden = remembered.length === 0;
  $('import-summary').textContent = summary.join(' ');
  table.tBodies[0].replaceChildren(...contacts.map((c, i) => el('tr', {},
    el('td', {}, String(i + 1)), el('td', {}, String(c.rows.length)), el('td', {}, c.file),
    el('td', {}, ...(i === 0 ? ['first contact'] : moveSelect(s, i))))));
  for (const [i, { key, tilt }] of chosen) {
    const select = document.querySelector(`#import-table select[data-contact="${i}"]`);
    if (!select) continue;
    select.value = key;
    document.querySelector(`input[data-tilt="${i}"]`).value = tilt;
  }
}

/** Read the last import's files again, asking for each file's columns,
 *  the map kept for it chosen to start with. */
export function remapColumns(s) {
  importFiles(s, s.imported.files, { ask: true });
}

/** Read the chosen files (an array of File) in name order; one bad file
 *  refuses them all. They are kept, to be read again when a unit changes. */
export async function importFiles(s, files, { ask = false } = {}) {
  $('import-error').textContent = '';
  const sorted = [...files].sort((a, b) => a.name.localeCompare(b.name, 'en', { numeric: true }));
  const contacts = [];
  const summary = [];
  const remembered = [];
  let samplePeriod = null;
  // A refused file leaves nothing imported (the run on screen stays).
  const refuse = (message) => {
    s.imported = { files, contacts: [], summary: [], remembered: [], samplePeriod: null };
    showImport(s);
    $('import-error').textContent = message;
  };
  for (const file of sorted) {
    const limit = s.names.limits.max_file_bytes;
    if (file.size > limit) {
      return refuse(`${file.name}: the file is ${(file.size / 1048576).toFixed(1)} MB, more than the ${limit / 1048576} MB this tool reads`);
    }
    try {
      const text = await file.text();
      let options = importOptions(null);
      let header = wrenchCsvHeader(text, options);
      options = importOptions(header.names);
      header = wrenchCsvHeader(text, options);
      if (header.unmatched.length > 0 || (ask && options.columns)) {
        const columns = await askColumns(s, file.name, header, options.columns);
        if (columns === null) return refuse(`${file.name}: its columns were not mapped, so it was not read`);
        options = { ...options, columns };
      }
      if (options.columns) remembered.push(header.names);
      const read = importWrenchCsv(text, options);
      for (const rows of read.measurements) contacts.push({ rows, file: file.name });
      summary.push(readAs(file.name, read));
      samplePeriod ??= read.sample_period_s;
    } catch (err) {
      if (!checkBroken(s, err)) refuse(`${file.name}: ${err.message}`);
      return;
    }
  }
  s.imported = { files, contacts, summary, remembered, samplePeriod };
  showImport(s);
}

/** Run the imported contacts with the moves chosen between them, and the
 *  tare and gate asked for. */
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
  const given = { measurements: s.imported.contacts.map((c) => c.rows), moves };
  const tare = $('import-tare').value.trim();
  if (tare !== '' && tare !== '0') given.tare = { samples: Number(tare) };
  if ($('import-gate').checked) given.gate = 0.999;
  if (s.imported.samplePeriod !== null) given.sample_period_s = s.imported.samplePeriod;
  try {
    s.app.loadRecorded(given);
    $('import-error').textContent = '';
    startScenario(s);
  } catch (err) {
    if (checkBroken(s, err)) return;
    $('import-error').textContent = err.message;
    $('import-error').scrollIntoView({ block: 'nearest' });
  }
}
