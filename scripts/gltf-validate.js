// The node half of scripts/gltf-validate: runs glTF-Validator on each file named and prints its
// counts and errors. Exit 0: no errors; 1: some file has errors; 2: the validator failed to run.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // every issue
    // External buffers and images resolve beside the file.
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)),
                    (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
      }),
  });
  const issues = report.issues;
  console.log(`${issues.numErrors} errors ${issues.numWarnings} warnings ${issues.numInfos} infos ${file}`);
  for (const m of issues.messages) {
    if (m.severity === 0) console.log(`  error ${m.code} ${m.pointer || ''}: ${m.message}`);
  }
  return issues.numErrors;
}

(async () => {
  let errors = 0;
  for (const file of process.argv.slice(2)) errors += await validate(file);
  process.exit(errors > 0 ? 1 : 0);
})().catch((e) => {
  console.error(`gltf-validate: ${e}`);
  process.exit(2);
});
