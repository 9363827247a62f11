// The README's Node example: the paper's first contact sequence, headless.
//   npm install contact-ekf-0.1.0.tgz && node paper-seq1.cjs   (the tarball: make package)
const { runScenario } = require('contact-ekf');

const result = runScenario({ preset: 'paper-seq1', seed: 0 });
for (const c of result.contacts) {
  const move = c.move === null ? 'first contact' : JSON.stringify(c.move);
  const open = Object.keys(c.determined).filter((k) => !c.determined[k]);
  const e = c.estimate;
  console.log(
    `contact ${c.index} (${move}): F ${e.force.toFixed(3)} N, α ${e.alpha_deg.toFixed(2)}°, ` +
      `β ${e.beta_deg.toFixed(2)}°, γ ${e.gamma_deg.toFixed(2)}°, ` +
      `y ${(e.y * 1e3).toFixed(2)} mm, z ${(e.z * 1e3).toFixed(2)} mm; ` +
      `undetermined: ${open.join(', ') || 'none'}`,
  );
}
console.log(`P after contact 1, angle block: ${result.contacts[0].covariance[1].slice(1, 4).map((v) => v.toFixed(4)).join(' ')}`);
console.log(`identified: ${result.identified} after ${result.contacts_used} contacts`);

try {
  runScenario({ truth: { alpha_deg: 95 } });
} catch (err) {
  console.log(`bad input: ${err.message}`);
}
