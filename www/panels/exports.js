// Exports: the run as JSON, its readings, traces and P as CSV, and the
// canvases as 1920×1080 PNGs for slides. What goes wrong is said on the
// page, never thrown.
import { look, sceneLook } from '../display.js';
import { download } from '../dom.js';
import { drawTraces, ghostPose, truthPose } from '../draw.js';
import { attempt } from '../errors.js';
import { drawScene } from '../scene.js';
import { figureName, shownFigure } from './figures.js';
import { drawHeat } from './heat.js';

/** Each export button's id, its file, the file's type and how it is made. */
export const FILES = [
  ['export-json', 'contact-ekf-result.json', 'application/json', (s) => JSON.stringify(s.app.result(), null, 2)],
  ['export-samples', 'contact-ekf-samples.csv', 'text/csv', (s) => s.app.readingsCsv()],
  ['export-traces', 'contact-ekf-traces.csv', 'text/csv', (s) => s.app.tracesCsv()],
  ['export-p', 'contact-ekf-covariance.csv', 'text/csv', (s) => s.app.covarianceCsv()],
];

/** Save the file `name` of `type` that `make(s)` makes. */
export function exportFile(s, name, type, make) {
  const made = attempt(s, () => make(s));
  if (made.ok) download(name, made.result, type);
}

/** `file`: a canvas redrawn at 1920×1080 by `draw(canvas, look)` with its
 *  text scaled by `scale` (whatever the screen's size); `draw` says whether it drew. */
function savePng(s, file, scale, draw) {
  const c = document.createElement('canvas');
  c.width = 1920;
  c.height = 1080;
  if (draw(c, look(s, scale, 1))) c.toBlob((blob) => blob && download(file, blob));
}

/** The scene, the traces and the heat panel's view, each as a PNG. */
export function savePngs(s) {
  const ghost = s.view.ghost && s.shown.truth ? ghostPose(s) : null;
  savePng(s, 'contact-ekf-scene.png', 2.2, (c, lk) => attempt(s, () => drawScene(c.getContext('2d'), sceneLook(s, lk), truthPose(s), ghost)).ok);
  savePng(s, 'contact-ekf-traces.png', 2.2, (c, lk) => drawTraces(s, c, lk).ok);
  savePng(s, 'contact-ekf-heatmap.png', 2.6, (c, lk) => drawHeat(s, c, lk).ok);
}

/** The contact shown per contact, as its figure. */
export function saveFigurePng(s) {
  const k = shownFigure(s);
  const name = figureName(s, k).toLowerCase().replace(/[ .]+/g, '-');
  savePng(s, `contact-ekf-${name}.png`, 2.2, (c, lk) => attempt(s, () => s.app.drawTraces(c, lk, k)).ok);
}
