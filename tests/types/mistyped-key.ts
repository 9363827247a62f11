// A config with mistyped keys: `make test-types` checks that this does NOT
// compile under `tsc --strict`, and that the errors name `sedd` and
// `alhpa_deg`.
import { runScenario } from '../../pkg/contact_ekf.js';
import type { ScenarioConfig } from '../../pkg/contact_ekf.js';

const config: ScenarioConfig = { preset: 'paper-seq1', sedd: 3 };
runScenario(config);
runScenario({ truth: { alhpa_deg: 30 } });
