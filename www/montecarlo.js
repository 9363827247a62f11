// One of the page's Monte Carlo workers, off the page's thread, so the page
// keeps animating. It builds the batch from the config, then makes the runs
// it is handed, a chunk at a time, and sends their outcomes back. The page
// records every worker's chunks in run order, so any number of workers
// gives the bits of one. The page stops it with Worker.terminate().
import init, { MonteCarlo } from '../pkg/contact_ekf.js';

let batch = null;
self.onmessage = async ({ data }) => {
  try {
    if (data.config !== undefined) {
      // The single-file page hands over its compiled module; otherwise fetch it.
      await init(data.wasm ? { module_or_path: data.wasm } : undefined);
      batch = new MonteCarlo(data.config);
      self.postMessage({ type: 'ready' });
    } else {
      const outcomes = batch.outcomes(data.start, data.count);
      self.postMessage({ type: 'outcomes', outcomes }, [outcomes.numbers.buffer]);
    }
  } catch (err) {
    self.postMessage({ type: 'error', message: err.message });
  }
};
