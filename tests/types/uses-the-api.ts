// A TypeScript program that uses the API as the package's .d.ts types it:
// `make test-types` checks that it compiles under `tsc --strict`. It is
// never run; each line stands for what a caller may write.
import init, {
  App,
  MonteCarlo,
  catalogue,
  explainSample,
  filterContact,
  parseWrenchCsv,
  runMonteCarlo,
  runScenario,
} from '../../pkg/contact_ekf.js';
import type {
  Catalogue,
  ContactChange,
  ContactEkfError,
  ContactResult,
  FilterKind,
  Look,
  MonteCarloConfig,
  MonteCarloResult,
  Outcomes,
  PerState,
  SampleExplanation,
  ScenarioConfig,
  ScenarioResult,
  Snapshot,
  StateRow,
  LogEntry,
  TableRow,
  StrategyStats,
  Uncertainty,
} from '../../pkg/contact_ekf.js';

export async function main(canvas: HTMLCanvasElement): Promise<void> {
  await init();

  // A scenario: every field optional, moves as the API writes them.
  const config: ScenarioConfig = {
    preset: 'paper-seq1',
    seed: 7,
    truth: { alpha_deg: 30, force: 5 },
    prior_sigma: { y: 0.004 },
    geometry: { r: 0.0125 },
    filter: 'ukf',
    ukf: { alpha: 1, beta: 2, kappa: 0 },
    covariance_update: 'joseph',
    strategy: 'greedy',
    moves: ['turn', { tilt_deg: 26 }, ['turn', 'reverse']],
    noise_sigma: [0.05, 0.05, 0.05, 0.001, 0.001, 0.001],
    turn_map: 'fixed-force-direction',
    mismatch: { compliance_deg_per_newton: 0.1 },
    record_trace: true,
  };
  const result: ScenarioResult = runScenario(config);
  const defaults: ScenarioResult = runScenario();
  const first: ContactResult = result.contacts[0];
  const alpha: number = first.estimate.alpha_deg;
  const sigma: PerState<number> = first.std;
  const change: ContactChange | null = first.move;
  const at: number | null = result.identified_at;
  const nees: number | undefined = result.consistency?.nees?.value;
  const trace: number[] | undefined = first.trace?.std.force;
  const crossed: number | null = first.information.crossed_at.alpha_deg;
  const determined: boolean = first.determined.z;
  const fingerprints: string[] = [result.fingerprint, defaults.fingerprint];
  console.log(alpha, sigma.force, change, at, nees, trace, crossed, determined, fingerprints, first.covariance[1][2]);

  // Recorded data: rows, or one flat Float64Array per contact.
  const rows = parseWrenchCsv('Fx,Fy,Fz,Mx,My,Mz\n1,2,3,0.1,0.2,0.3\n');
  runScenario({ measurements: [rows[0], new Float64Array(12)], moves: ['turn'] });

  // One sample through eqs. (1)–(5).
  const step: SampleExplanation = explainSample(config, 1, 1);
  console.log(step.K[0][0], step.P_post[5][5], step.nis);

  // The low-level filter, numbers in and out as Float64Arrays.
  const filter: FilterKind = 'iekf';
  const out: Float64Array = filterContact(new Float64Array(42), [0, 0, 5, 0, 0, 0], [], -1, 0.0125, 0.2, true, filter);
  filterContact(out, new Float64Array(6), new Float64Array(0), 1, 0.0125, 0.2, false);

  // The catalogue the page lists.
  const cat: Catalogue = catalogue();
  const names: string[] = cat.settings.map((s) => `${s.name} ${s.kind} ${s.min}–${s.max}`);
  console.log(names, cat.limits.max_runs, cat.states[0].to_display);

  // Monte Carlo: at once, or a few runs at a time with a worker's chunks.
  const batch: MonteCarloConfig = { runs: 20, strategies: ['random', 'greedy'], truth_ranges: { force: [3, 8] }, seed: 3 };
  const stats: MonteCarloResult = runMonteCarlo(batch);
  const row: StrategyStats = stats.strategies[0];
  const mean: number | null = row.mean_contacts;
  console.log(mean, row.nees.within, row.histogram.length, stats.truth_ranges.alpha_deg[1]);
  const worker = new MonteCarlo(batch);
  const page = new MonteCarlo(batch);
  const chunk: Outcomes = worker.outcomes(0, worker.total());
  const numbers: Float64Array = chunk.numbers;
  const done: number = page.record(chunk);
  const table: TableRow[] = page.table();
  const band: boolean = table[0].nis.within;
  const filterShown: string | null = table[0].filter;
  console.log(numbers.length, done, band, filterShown, table[0].mean_contacts, page.csv());
  const shown: MonteCarloResult = page.result();
  console.log(shown.max_contacts, shown.strategies[0].histogram[3]);
  worker.free();
  page.free();

  // The app the page drives.
  const app = new App();
  app.loadPreset('paper-seq2');
  app.setSetting('samples_per_contact', '300');
  app.setRace(['ekf', 'ukf']);
  const filtered: number = app.step(50);
  app.applyMove({ tilt_deg: -26 });
  app.applyMove(['turn', 'reverse']);
  const more: boolean = app.nextContact();
  const snapshot: Snapshot = app.state();
  const settings = app.settings();
  const seed: string | null = settings['seed'];
  const state: StateRow = snapshot.states[0];
  const log: LogEntry[] = app.log();
  const label: string | null = log[0]?.move_label ?? null;
  console.log(filtered, more, snapshot.caption, state.standing, `${state.estimate} ± ${state.sigma} ${state.unit}`, label, seed);
  const back: ScenarioConfig = app.scenarioConfig();
  const link = app.linkState();
  app.replay(link.config, link.moves, link.by_hand);
  app.replay(back, []);
  const ellipses: Uncertainty = app.uncertainty(1, 2);
  console.log(ellipses.stages[0].axes, app.explain(null, null).x_post, app.log()[0]?.result.index);
  const look: Look = { scale: 2, text: 1.25, contrast: true };
  app.drawTraces(canvas, look, 2);
  app.drawTraces(canvas, 1);
  app.drawHeatmap(canvas, 'correlation', 1);
  console.log(app.samplesMade(), app.readingsCsv(), app.result().contacts_used);
  app.free();

  // Errors carry what is wrong.
  try {
    runScenario({ samples_per_contact: 1 });
  } catch (e) {
    const err = e as ContactEkfError;
    console.log(err.path, err.kind, err.expected, err.actual);
  }
}
