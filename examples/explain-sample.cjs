// One sample of the paper's first sequence through eqs. (1)–(5), headless:
// sample 37 of contact 2, just after the Turn.
//   npm install contact-ekf-0.1.0.tgz && node explain-sample.cjs   (the tarball: make package)
const { explainSample } = require('contact-ekf');

const e = explainSample({ preset: 'paper-seq1' }, 2, 37);
const states = ['F', 'α', 'β', 'γ', 'y', 'z'];
const channels = ['Fx', 'Fy', 'Fz', 'Mx', 'My', 'Mz'];
const fixed = (v) => v.toFixed(4).padStart(8);
console.log(`contact ${e.contact}, sample ${e.sample}, turn sign ${e.turn_sign}`);
console.log(`z − h(x̂⁻) = ν: ${channels.map((c, i) => `${c} ${fixed(e.innovation[i])}`).join(' ')}`);
console.log(`channels that inform (non-zero rows of H): ${channels.filter((_, i) => e.H[i].some((v) => v !== 0)).join(', ')}`);
console.log(`S diagonal: ${e.S.map((row, i) => row[i].toExponential(3)).join(' ')}`);
console.log(`K ν moves: ${states.map((s, i) => `${s} ${(e.x_post[i] - e.x_prior[i]).toExponential(2)}`).join(', ')}`);
console.log(`NIS of this sample: ${e.nis.toFixed(3)}`);
