// The page's one state object: what the panels read and the actions change.
// Everything else in www/ is functions of it and constants.
import { $ } from './dom.js';
import { ORBIT_HOME } from './uncertainty.js';

/** The state of a page just opened, before the WebAssembly module is loaded. */
export function createState() {
  return {
    /** The names, units, moves, settings and limits, from Rust (catalogue()). */
    names: null,
    /** The WebAssembly App, its last snapshot (App.state()), and the view
     *  the scene, states, P and consistency show: the snapshot, or the run
     *  right after the contact Per contact browses (App.state(k)). */
    app: null,
    snap: null,
    shown: null,
    /** How many contacts the log shows. */
    shownContacts: -1,
    // Each screen's run (screens.js): the Lab's and the Challenge's apps.
    runs: {},
    /** The module trapped or panicked: nothing more can be done but reload. */
    broken: false,
    canvases: { scene: $('scene'), traces: $('traces'), heatmap: $('heatmap') },
    /** What needs drawing in the next frame. */
    dirty: { scene: true, traces: true, heat: true },
    /** The heat panel's view, the estimate drawn in the scene or not, the ellipses' pair. */
    view: { heat: 'raw', ghost: true, pair: [4, 5] },
    /** The ellipsoid view's orientation, in radians; turned by drag and arrow keys. */
    orbit: { ...ORBIT_HOME },
    /** The pointer dragging the ellipsoid: where it was last. */
    drag: null,
    /** The traces: the whole run, or one contact alone (`contact`; null follows the current one). */
    figure: { per: false, contact: null },
    /** Playback: samples a second, the fraction of a sample carried to the
     *  next frame, a scripted run playing itself, the move being animated. */
    player: { playing: true, speed: 200, carry: 0, auto: false, waitUntil: 0, anim: null, last: 0 },
    /** Projector mode and the text size. */
    display: { projector: false, text: 1 },
    /** Race the filters, or not; the app keeps the race across resets and settings. */
    race: { on: false },
    /** The inside-one-sample panel, and the (contact, sample) it shows; null follows the run. */
    inside: { open: false, at: null },
    /** The Monte Carlo batch running or last done; the quarter of it last announced. */
    mc: { workers: [], batch: null, pending: new Map(), handed: 0, chunk: 0, quarter: -1, started: 0, config: null, csv: '', result: null },
    /** The files chosen last, the recorded contacts imported from them
     *  ({ rows, file } each), how each file was read, the headers whose
     *  kept column maps it used, and the sample period of the first file
     *  with a time column. */
    imported: { files: [], contacts: [], summary: [], remembered: [], samplePeriod: null },
    /** The Lesson told (App.lesson()'s steps), the step shown, the class's
     *  ticks before a contact and their verdicts after it; null until shown. */
    lesson: null,
    /** The Lesson's timer while it goes on by itself. */
    lessonTimer: 0,
    /** The Challenge: its seed, the round, each round's counts, whether this one is over. */
    challenge: null,
    /** Whether the last input was a key, not a pointer. */
    keyboardFocus: false,
    /** Read by `make bench` and the tests (window.contactEkf): the time each
     *  drawn frame took and each canvas's share of it, in milliseconds, and
     *  the last Monte Carlo batch. */
    measured: { frameTimes: [], partTimes: { scene: [], traces: [], heatmap: [] }, monteCarlo: undefined },
  };
}
