// The glossary: every term the page uses, defined for a student who knows a
// Kalman filter but not the paper; the Glossary dialog lists them in
// alphabetical order, each under its anchor (#glossary-<id>). A term marked
// on the page (`<a class="term" data-term="id">`) shows its definition on
// hover and on keyboard focus, in a tooltip its aria-describedby names,
// which Escape dismisses; a click opens the dialog at the term.
import { $, el } from './dom.js';

/** [id, term, sort key, definition, ids of related terms]. */
const TERMS = [
  ['f', 'F (contact force)', 'F', 'The magnitude of the force between the peg and the surface, in newtons: the first of the six states.'],
  ['alpha', 'α (contact angle)', 'alpha', 'The angle between the grasped peg and the surface it touches. A Tilt changes it by the known Δα.', ['tilt', 'theta']],
  ['beta', 'β (grasp error)', 'beta', 'How far the peg is tilted in the gripper, the grasping angle error. A Turn flips its sign.', ['turn', 'theta']],
  ['gamma', 'γ (friction angle)', 'gamma', 'The angle between the contact force and the surface normal, set by friction. Reversing the sliding flips its sign.', ['reverse', 'theta']],
  ['yz', 'y, z (contact offsets)', 'y, z', 'Where the real contact point lies from the ideal one, across and along the peg (millimetres on the page, metres inside). One contact sees only one combination of them, the moment arm.', ['moment-arm']],
  ['state', 'state (the six uncertainties)', 'state', 'What the filter estimates: F, α, β, γ, y and z, constant within a contact (no process noise), carried from contact to contact by the known move.'],
  ['theta', 'θ = α + β + γ', 'theta', 'The direction of the force in the sensor frame. Fy, Fz and Mx depend on the three angles only through this sum, so one contact can tell the sum but not the angles apart.', ['dependency']],
  ['moment-arm', 'moment arm', 'moment arm', 'The lever of the force about the sensor, cos θ·(L + z) − sin θ·(r − y): the one combination of y and z a contact measures through Mx. A move that changes θ or mirrors y gives another combination.', ['yz']],
  ['turn-sign', 'turn sign s', 's', '+1 before any Turn and −1 after an odd number of Turns: it flips the sign of Fy and Mx (the paper\'s eq. 14 for s = +1, eq. 16 for s = −1).', ['turn']],
  ['contact', 'contact', 'contact', 'One touch of the peg on the surface, during which the sensor takes a number of samples (200 by default) and the state does not change. A dashed line in the traces marks a new contact.'],
  ['sample', 'sample', 'sample', 'One reading of the wrist force/torque sensor: six numbers, Fx, Fy, Fz, Mx, My, Mz. The filter makes one update per sample.', ['wrench']],
  ['wrench', 'wrench (Fx, Fy, Fz, Mx, My, Mz)', 'wrench', 'The force and moment the sensor reads, in its own frame. Only Fy, Fz and Mx depend on the state; Fx, My and Mz are zero in the model and carry noise only, so the Kalman gain gives them no weight.'],
  ['move', 'move', 'move', 'A known robot action between two contacts: Turn, Tilt or Reverse. It carries the estimate and P into the next contact by x′ = T x + b, P′ = T P Tᵀ (the paper\'s eq. 9).', ['turn', 'tilt', 'reverse', 'combined']],
  ['turn', 'Turn 180°', 'Turn', 'Rotate the peg 180° about the gripper axis: the turn sign s flips, β → −β and the lateral offset is mirrored, y → −y. The next contact sees α − β + γ instead of α + β + γ, which separates β (key T).', ['turn-map']],
  ['tilt', 'Tilt Δα', 'Tilt', 'Rotate the end effector by a known angle Δα in the plane (26° by default, its sign chosen to keep α within 5°–85°): α → α + Δα. The angle sum only shifts by the known Δα, so it adds no angle information, but it turns the force, which separates y from z (key A).'],
  ['reverse', 'Reverse sliding', 'Reverse', 'Slide the peg the other way: friction then tilts the force to the other side of the normal, γ → −γ. The next contact sees α + β − γ, which separates γ (key R).'],
  ['combined', 'combined move', 'combined move', 'Several moves made in one change of contact (for example Turn + Reverse, the paper\'s stated future work): the product of their maps, so one contact sees what each would have shown.'],
  ['turn-map', 'Turn map', 'Turn map', 'How a Turn carries the state: eq. (11), the paper\'s β′ = −β with α kept (the default); "force kept", α′ = α + 2β so the force keeps its direction; "geometry", which also moves the contact to the peg\'s other edge (z′ = z − 2rβ).'],
  ['excite', 'excite (● on a move)', 'excite', 'A move excites a state when it changes how that state enters the readings (Turn: β, Tilt: α, Reverse: γ; Tilt for y and z when only they remain). The ● marks the moves that excite a state still undetermined: the candidates the random strategy picks from.', ['gain']],
  ['gain', 'information gain (+n on a move)', 'information gain', 'The "+18.0" on a move button: by how much the next contact is predicted to shrink the undetermined states\' block of P, as the drop in ln det P, in nats. It is computed from the current estimate and the last contact\'s noise, before any new data. The greedy strategy takes the largest.', ['nats', 'log-det']],
  ['nats', 'nats', 'nats', 'The unit of a natural logarithm. A drop of 1 nat in ln det P means det P shrinks by a factor e ≈ 2.72.', ['log-det']],
  ['log-det', 'log det P drop', 'log det P', 'ln det P before a contact minus after it, in nats: how much the contact shrank the volume of the uncertainty. The Information ledger lists it per contact.', ['nats']],
  ['estimate', 'estimate x̂', 'estimate', 'The filter\'s current value of each state, the solid line in the traces and the dashed outline in the scene. x̂⁻ is before a sample\'s update, x̂⁺ after it.'],
  ['truth', 'truth', 'truth', 'The value the simulation used to make the readings, drawn dashed. A real robot never sees it; recorded data has none, so it has no NEES.'],
  ['prior', 'prior', 'prior', 'What the filter assumes before the first contact: the initial guess (F₀, α₀, β₀, γ₀) and a σ for each state (by default 1 N, 10° on the angles, 8 mm on y and z), which form the first P.', ['p']],
  ['sigma', 'σ (standard deviation)', 'sigma', 'The square root of a diagonal entry of P, σᵢ = √Pᵢᵢ: the filter\'s own estimate of its typical error in that state, in the state\'s display unit.'],
  ['band', '±2σ band', '2σ band', 'The shaded band from estimate − 2σ to estimate + 2σ. If the filter is consistent and the errors are Gaussian, the truth lies inside it about 95% of the time.', ['sigma', 'ellipse']],
  ['ellipse', '2σ ellipse, ellipsoid', 'ellipse', 'The region of two (or three) states within two standard deviations under P. One contact shrinks the y–z ellipse to a thin line along the unknown direction; a dependency shows as a long, tilted ellipse.', ['band']],
  ['p', 'P (error covariance)', 'P', 'The filter\'s 6×6 covariance of its estimation error: σ² on the diagonal, how errors go together off it. It shrinks as samples come in and says which states are determined.', ['sigma', 'rho', 'si-units']],
  ['rho', 'ρ (correlation)', 'rho', 'ρᵢⱼ = Pᵢⱼ / √(Pᵢᵢ Pⱼⱼ), from −1 to 1: how strongly two states\' errors move together. After one contact each pair of angles has ρ = −0.5 and y–z nearly −1.', ['dependency']],
  ['relative', 'P relative to the prior', 'relative', 'Pᵢⱼ / (σ₀ᵢ σ₀ⱼ): each entry of P divided by the prior\'s standard deviations, the share of the prior uncertainty left (1 on the diagonal: nothing learnt yet).'],
  ['determined', 'determined (✓)', 'determined', 'A state whose σ is at or below its tolerance. When all six are, the run is identified.', ['tolerance', 'identified']],
  ['undetermined', 'undetermined, open (?)', 'undetermined', 'A state whose σ is still above its tolerance. "Open" means it is linked to no other state: its σ may have fallen, but not yet to its tolerance.', ['dependency']],
  ['dependency', 'dependency, linked (↔)', 'dependency', 'Undetermined states whose errors are strongly correlated: the data pins down a combination of them (only the sum α + β + γ, or one combination of y and z) but not each one. Found from the eigen-directions of their correlation matrix (for a pair, |ρ| ≥ ½).', ['rho', 'theta']],
  ['tolerance', 'tolerance', 'tolerance', 'The σ at or below which a state counts as determined, in physical units: 0.05 N, 0.5° and 0.5 mm by default. In SI units a 0.5 mm σ is a variance of 2.5 × 10⁻⁷ m², which a matrix printed to four decimals shows as 0.0000.', ['si-units']],
  ['identified', 'identified', 'identified', 'Every one of the six states determined: the contacts needed are the run\'s result.'],
  ['strategy', 'strategy', 'strategy', 'How the next contact is chosen. Random (the paper\'s): uniformly among the marked moves. Greedy: the move, single or combined, of the largest predicted information gain. Eigen (the paper\'s reference [1]): the move the readings are most sensitive to along P\'s least determined direction (scaled by the prior). Scripted: a preset\'s fixed sequence.', ['gain', 'excite']],
  ['seed', 'seed', 'seed', 'The number that starts the random generators (noise, random truth, the random strategy): the same seed gives the same run, bit for bit.'],
  ['noise', 'sensor noise σ, R', 'R', 'Force σ and moment σ: the standard deviation of the simulated sensor noise. R, the measurement noise covariance, is estimated from each contact\'s own samples (the paper\'s §4).'],
  ['innovation', 'innovation ν', 'innovation', 'ν = z − h(x̂⁻): what a sample reads minus what the model predicted from the estimate. A consistent filter\'s innovations look like noise with covariance S.', ['s', 'nis']],
  ['s', 'S (innovation covariance)', 'S', 'S = H P⁻ Hᵀ + R: the covariance the filter expects its innovation to have, from its own uncertainty (H P⁻ Hᵀ) and the sensor noise (R).'],
  ['h', 'H (Jacobian)', 'H', 'H = ∂h/∂x: how each channel of the model\'s wrench changes with each state, at the current estimate. The EKF re-linearises with it at every sample.'],
  ['gain-k', 'Kalman gain K', 'Kalman gain', 'K = P⁻ Hᵀ S⁻¹: how much of the innovation each state takes; the update is x̂⁺ = x̂⁻ + K ν. Channels that do not depend on the state get no weight.'],
  ['joseph', 'Joseph form', 'Joseph form', 'The covariance update P⁺ = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ, the default: it keeps P symmetric and positive in floating point. Equal in exact arithmetic to the paper\'s eq. (5), P⁺ = (I − K H) P⁻, which the P update setting also offers.'],
  ['ekf', 'EKF', 'EKF', 'Extended Kalman filter, the paper\'s: linearises the measurement model once per sample at the current estimate. Its linearisation makes P a little too small here, which thousands of Monte Carlo runs detect.', ['consistency']],
  ['iekf', 'Iterated EKF (IEKF)', 'IEKF', 'An EKF that re-linearises at the updated estimate within each sample (Gauss–Newton) until the step is negligible: less linearisation error for more work.'],
  ['ukf', 'UKF', 'UKF', 'Unscented Kalman filter: passes a few sigma points through the measurement model instead of linearising it (van der Merwe\'s scaling, α 1, β 2, κ 0).'],
  ['batch', 'Batch MAP', 'batch', 'The maximum a posteriori estimate from every sample of every contact so far at once: the reference the recursive filters are compared with.'],
  ['race', 'race of filters', 'race', 'The four filters run on the same contacts and the same samples, their estimates in one chart, each with its own consistency check.'],
  ['nees', 'NEES', 'NEES', 'Normalised estimation error squared, eᵀ P⁻¹ e with e = x̂ − truth: the error measured in the filter\'s own σ. For a consistent filter it is χ² with 6 degrees of freedom (mean 6). One run is held to its upper 95% bound only: a small value is luck, not evidence.', ['anees', 'bounds']],
  ['nis', 'NIS', 'NIS', 'Normalised innovation squared, νᵀ S⁻¹ ν: needs no truth, so it checks recorded data too. The trace key\'s NIS counts the three channels that depend on the state (Fy, Fz, Mx), χ²(3), mean 3, averaged over the samples so far; Inside one sample\'s counts all six channels, the three zero ones adding noise only, so its mean is 6.', ['pooled-nis', 'bounds']],
  ['pooled-nis', 'pooled NIS', 'pooled NIS', 'The NIS averaged over every sample of every Monte Carlo run. Over so many samples its 95% band around 3 is very narrow (about ±0.01), so even a slight over-confidence shows.', ['nis', 'consistency']],
  ['anees', 'ANEES and its band', 'ANEES', 'Average NEES over the Monte Carlo runs. For a consistent filter N runs give χ²(6N)/N, mean 6, whose 95% band narrows as N grows (5.53–6.49 for 200 runs).', ['nees', 'bounds']],
  ['bounds', '95% bounds, band', '95% bounds', 'The range a consistent filter\'s NEES or NIS falls in 95% of the time: the 2.5% and 97.5% quantiles of its χ² distribution (divided by the count for a mean). ✓ inside, ✗ outside.'],
  ['consistency', 'consistency (✓ / ✗)', 'consistency', 'A filter is consistent when its errors are as large as its P says: NEES and NIS within their 95% bounds (✓). Above them (✗) the filter is over-confident, its P too small; below, under-confident.', ['nees', 'nis']],
  ['monte-carlo', 'Monte Carlo', 'Monte Carlo', 'Many runs, each with its own random truth and noise, to compare strategies and filters on average: contacts needed, ANEES, pooled NIS and final error.'],
  ['final-error', 'final error (σ)', 'final error', 'The RMS over the runs of each state\'s final error in units of its final σ; the table shows the largest of the six. About 1 for a consistent filter.'],
  ['si-units', 'SI units vs display units', 'SI units', 'Inside, the filter works in newtons, radians and metres (SI); the page shows degrees and millimetres. Raw P is printed in SI, as the paper prints it, where its cells have room for four decimals, so millimetre offsets print as 0 (a σ of 5 mm is a variance of 0.000025 m²); where they have not, as σ in display units (N, °, mm) on the diagonal and ρ off it.', ['power']],
  ['power', '× 10⁻⁴ SI', 'power of ten', 'A matrix printed with a common factor: every entry shown times 10⁻⁴ (or the power given) is the value in SI units, as the paper\'s eqs. 19–20 print P.', ['si-units']],
  ['model-mismatch', 'model mismatch', 'model mismatch', 'The experiment preset adds what the model leaves out (a compliance rotation proportional to F and a sensor bias), so its estimates are biased the way the paper\'s are and the consistency check can flag it.'],
  ['r-l', 'r, L (geometry)', 'r', 'r, the peg radius (12.5 mm by default), and L = 128.5 mm, the distance from the force sensor to the ideal contact point along the gripper axis.'],
  ['gate', 'outlier gate', 'gate', 'With recorded data: a sample whose NIS is beyond the 99.9% quantile of χ²(3) is left out of the update.', ['nis']],
  ['tare', 'tare', 'tare', 'Recorded samples taken before the peg touched: their mean is the sensor\'s bias, subtracted from every reading, and their variance gives R.'],
];

/** The entries by id. */
const BY_ID = new Map(TERMS.map(([id, term, sort, definition, see = []]) => [id, { id, term, sort, definition, see }]));

/** The anchor of a term in the dialog. */
const anchor = (id) => `glossary-${id}`;

/** A term's definition, for a tooltip ("NEES: Normalised …"). */
export function define(id) {
  const t = BY_ID.get(id);
  if (!t) throw new Error(`glossary: no term "${id}"`);
  return `${t.term}: ${t.definition}`;
}

/** A link to a term's entry; buildGlossary gives it its tooltip. */
export const termLink = (id, text) => el('a', { class: 'term', href: `#${anchor(id)}`, dataset: { term: id } }, text);

let tips = 0;
/** The tooltip of `term`, `text` in it, made (after it) or updated. */
export function tipFor(term, text) {
  let tip = term.getAttribute('aria-describedby') && $(term.getAttribute('aria-describedby'));
  if (!tip) {
    tip = el('span', { role: 'tooltip', class: 'tip', id: `tip-${++tips}`, hidden: true });
    term.setAttribute('aria-describedby', tip.id);
  }
  tip.textContent = text;
  return tip;
}

/** The Glossary dialog's list, alphabetically, and every marked term's tooltip. */
export function buildGlossary() {
  const entries = [...BY_ID.values()].sort((a, b) => a.sort.localeCompare(b.sort, 'en', { sensitivity: 'base' }));
  $('glossary-list').replaceChildren(...entries.flatMap((t) => [
    el('dt', { id: anchor(t.id), tabindex: -1, dataset: { sort: t.sort } }, el('dfn', {}, t.term)),
    el('dd', {}, t.definition, ...(t.see.length === 0 ? [] : [' See ', ...t.see.flatMap((id, i) => [
      i === 0 ? '' : i === t.see.length - 1 ? ' and ' : ', ',
      el('a', { href: `#${anchor(id)}` }, BY_ID.get(id).term)]), '.'])),
  ]));
  // Each tooltip follows its term, or the label holding it: a label's text
  // names its input, without the definition.
  for (const term of document.querySelectorAll('a.term[data-term]')) {
    if (!term.closest('dialog')) (term.closest('label') ?? term).after(tipFor(term, define(term.dataset.term)));
  }
}

/** The Glossary dialog, at the term `id` when one is given. */
export function openGlossary(id = null) {
  const dialog = $('glossary');
  hide();
  if (!dialog.open) dialog.showModal();
  const entry = id && $(anchor(id));
  for (const dt of dialog.querySelectorAll('dt[data-shown]')) delete dt.dataset.shown;
  if (entry) {
    entry.dataset.shown = 'true';
    entry.scrollIntoView({ block: 'start' });
    entry.focus();
  }
}

/** The tooltip shown, and its term. */
const shown = { term: null, tip: null };

function hide() {
  if (shown.tip) shown.tip.hidden = true;
  shown.term = null;
  shown.tip = null;
}

/** Show the tooltip of `term` next to it, inside the window. */
function show(term) {
  const tip = $(term.getAttribute('aria-describedby'));
  if (!tip || !tip.classList.contains('tip')) return;
  if (shown.tip !== tip) hide();
  tip.hidden = false;
  shown.term = term;
  shown.tip = tip;
  const r = term.getBoundingClientRect();
  const width = tip.offsetWidth;
  const height = tip.offsetHeight;
  tip.style.left = `${Math.max(4, Math.min(r.left, window.innerWidth - width - 4))}px`;
  // Below the term, touching it so the pointer can move onto the tooltip;
  // above it where there is no room below.
  const below = r.bottom + height <= window.innerHeight;
  tip.style.top = `${below ? r.bottom : Math.max(0, r.top - height)}px`;
}

/** A marked term or its tooltip under `node`, as [term, tip]. */
function around(node) {
  const hit = node instanceof Element ? node.closest('.term, .tip') : null;
  if (!hit) return [null, null];
  if (hit.classList.contains('term')) return [hit, $(hit.getAttribute('aria-describedby'))];
  return [document.querySelector(`[aria-describedby="${hit.id}"]`), hit];
}

/** Tooltips on hover and focus, Escape to dismiss, links to the glossary. */
export function wireGlossary() {
  document.addEventListener('pointerover', (event) => {
    const [term] = around(event.target);
    if (term && term.classList.contains('term')) show(term);
  });
  document.addEventListener('pointerout', (event) => {
    if (!shown.tip) return;
    const [, from] = around(event.target);
    const [, to] = around(event.relatedTarget);
    // Moving between a term and its own tooltip keeps it; the focus does too.
    if (from === shown.tip && to !== shown.tip && document.activeElement !== shown.term) hide();
  });
  document.addEventListener('focusin', (event) => {
    const [term] = around(event.target);
    if (term && event.target === term) show(term);
    else hide();
  });
  document.addEventListener('focusout', (event) => {
    if (event.target === shown.term) hide();
  });
  document.addEventListener('keydown', (event) => {
    if (event.key === 'Escape' && shown.tip) {
      hide();
      event.preventDefault();
    }
  });
  // A scroll that moves the term leaves its tooltip behind: it goes.
  window.addEventListener('scroll', (event) => {
    if (shown.term && (event.target === document || event.target.contains?.(shown.term))) hide();
  }, { passive: true, capture: true });
  // A link to an entry opens the dialog there, without a fragment (the
  // address's fragment holds shared runs).
  document.addEventListener('click', (event) => {
    const link = event.target instanceof Element ? event.target.closest('a[href^="#glossary-"]') : null;
    if (!link) return;
    event.preventDefault();
    hide();
    openGlossary(link.getAttribute('href').slice('#glossary-'.length));
  });
}
