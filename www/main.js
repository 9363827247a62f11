// The page: its state, the WebAssembly App, the panels built from the
// catalogue, and the listeners wired. The estimates and the traces and the
// heatmap are drawn in Rust; the scene, the uncertainty views and the Monte
// Carlo histogram by scene.js, uncertainty.js and histogram.js.
import init, { App, catalogue } from '../pkg/contact_ekf.js';
import { redisplay } from './actions.js';
import { readDisplay } from './display.js';
import { $ } from './dom.js';
import { fitCanvases } from './draw.js';
import { showError } from './errors.js';
import { buildGlossary } from './glossary.js';
import { buildHelp } from './keys.js';
import { buildViews } from './panels/heat.js';
import { fillImportUnits } from './panels/import.js';
import { buildMonteCarlo } from './panels/montecarlo.js';
import { buildSettings } from './panels/settings.js';
import { openLink } from './panels/share.js';
import { buildMoves } from './panels/status.js';
import { setSpeed, startLoop, startScenario } from './player.js';
import { firstScreen, showScreen } from './screens.js';
import { createState } from './state.js';
import { wire } from './wire.js';

async function start(s) {
  // The single-file page (make dist) compiles the .wasm it carries into
  // `globalThis.contactEkfWasm`; served pages fetch it beside the script.
  const wasm = globalThis.contactEkfWasm;
  await init(wasm ? { module_or_path: wasm } : undefined);
  s.names = catalogue();
  buildSettings(s);
  buildMoves(s);
  buildViews(s);
  buildMonteCarlo(s);
  fillImportUnits(s);
  buildHelp();
  buildGlossary();
  readDisplay(s);
  redisplay(s);
  s.app = new App();
  setSpeed(s, Number($('speed').value));
  startScenario(s);
  openLink(s);
  wire(s);
  showScreen(s, firstScreen());
  fitCanvases(s);
  performance.mark('contact-ekf-ready');
  document.body.dataset.ready = 'true';
  startLoop(s);
}

const state = createState();
window.contactEkf = state.measured;
start(state).catch((err) => showError(`The app could not start: ${err && err.message ? err.message : err}`));
