// Validates .glb files with the Khronos glTF-Validator; prints each report's
// counts as JSON and exits 1 if any file has errors.
import { readFileSync } from 'node:fs';
import validator from 'gltf-validator';

let failed = false;
for (const path of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), {
    uri: path,
    maxIssues: 100,
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(JSON.stringify({ path, numErrors, numWarnings, numInfos, numHints,
    errors: messages.filter((m) => m.severity === 0) }));
  if (numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
