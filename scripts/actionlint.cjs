// actionlint over the workflow files given: every finding as FILE:LINE:COL: MESSAGE [KIND], exit 1
// on any, 2 on bad input. The npm package `actionlint` is actionlint compiled to WebAssembly, a
// library without a command line; scripts/setup.sh --lint installs it into .deps/npm. Being
// WebAssembly it runs no shellcheck or pyflakes on the `run:` scripts, as the native binary does
// where they are installed: it parses and type-checks the workflow itself.
"use strict";
const fs = require("node:fs");
const path = require("node:path");

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error("actionlint: no workflow file given");
  process.exit(2);
}
let createLinter;
try {
  ({ createLinter } = require(path.join(__dirname, "../.deps/npm/node_modules/actionlint")));
} catch (e) {
  console.error("actionlint: not installed in .deps/npm (run scripts/setup.sh --lint)");
  process.exit(2);
}
createLinter().then((lint) => {
  let findings = 0;
  for (const file of files) {
    let text;
    try {
      text = fs.readFileSync(file, "utf8");
    } catch (e) {
      console.error(`actionlint: cannot read ${file}: ${e.message}`);
      process.exit(2);
    }
    let results;
    try {
      results = lint(text, file);
    } catch (e) {
      // Its Go runtime panics, and stops for good, on YAML it cannot parse.
      console.log(`${file}: actionlint stopped (${e.message}): is it valid YAML?`);
      process.exit(1);
    }
    for (const r of results) {
      console.log(`${file}:${r.line}:${r.column}: ${r.message} [${r.kind}]`);
      findings += 1;
    }
  }
  process.exit(findings > 0 ? 1 : 0);
});
