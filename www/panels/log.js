// The contact log and its information ledger: what each contact taught.
import { $, el } from '../dom.js';
import { num, signed } from '../format.js';

/** The information ledger, from each contact's `information`: the drop in
 *  log det P, and each state's σ before → after, ✓ where it came within
 *  its tolerance. */
function showLedger(s, entries) {
  const { states } = s.names;
  $('ledger').tHead.replaceChildren(el('tr', {}, ...['contact', 'move', 'log det P drop (nats)',
    ...states.map((k) => `σ ${k.symbol} (${k.display_unit})`)].map((h) => el('th', { scope: 'col' }, h))));
  $('ledger').tBodies[0].replaceChildren(...entries.map((c) => {
    const info = c.result.information;
    // std in the API's units: the unit on screen (N, °), else SI (m), which to_display converts.
    const shown = (k, v) => num(v * (k.unit === k.display_unit ? 1 : k.to_display));
    return el('tr', {}, el('th', { scope: 'row' }, String(c.result.index)),
      el('td', {}, c.move_label ?? 'first contact'),
      el('td', {}, info.nats === null ? '—' : signed(info.nats, 1)),
      ...states.map((k) => {
        const at = info.crossed_at[k.key];
        const mark = at !== null ? ` ✓ at sample ${at}` : c.result.determined[k.key] ? ' ✓' : '';
        return el('td', {}, `${shown(k, info.std_before[k.key])} → ${shown(k, info.std_after[k.key])}${mark}`);
      }));
  }));
}

/** The log of every contact made: its move and reason, its table, P, notes and checks. */
export function updateLog(s) {
  const entries = s.app.log();
  s.shownContacts = entries.length;
  showLedger(s, entries);
  $('log').replaceChildren(...entries.map((c) => el('li', {},
    el('h3', {}, c.title),
    el('p', { class: 'reason' }, c.reason),
    el('div', { class: 'table-box', tabindex: 0, role: 'region', 'aria-label': `Contact ${c.result.index}: estimates, σ and status` }, el('table', {},
      el('thead', {}, el('tr', {}, ...c.header.map((h, i) => (i === 0 ? el('td', {}) : el('th', { scope: 'col' }, h))))),
      el('tbody', {}, ...c.rows.map((r) => el('tr', {}, el('th', { scope: 'row' }, r[0]), ...r.slice(1).map((v) => el('td', {}, v))))))),
    el('pre', { tabindex: 0, role: 'region', 'aria-label': `P after contact ${c.result.index}` }, c.p_text),
    el('p', {}, c.notes),
    el('p', { class: 'checks' }, c.checks))));
}
