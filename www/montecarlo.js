// The Monte Carlo batch runs here, off the page's thread, so the page keeps
// animating. It reports progress after every step; the page stops it with
// Worker.terminate().
import init, { MonteCarlo } from '../pkg/contact_ekf.js';

self.onmessage = async (event) => {
  // The single-file page hands over its compiled module; otherwise fetch it.
  await init(event.data.wasm ? { module_or_path: event.data.wasm } : undefined);
  let batch;
  try {
    batch = new MonteCarlo(event.data.config);
  } catch (err) {
    self.postMessage({ type: 'error', message: err.message });
    return;
  }
  const total = batch.total();
  const chunk = Math.max(10, Math.min(200, Math.ceil(total / 200)));
  let done = 0;
  while (done < total) {
    try {
      done = batch.step(chunk);
    } catch (err) {
      self.postMessage({ type: 'error', message: err.message });
      return;
    }
    self.postMessage({ type: 'progress', done, total });
  }
  try {
    self.postMessage({ type: 'done', result: batch.result(), csv: batch.csv(), table: batch.table() });
  } catch (err) {
    self.postMessage({ type: 'error', message: err.message });
  }
};
