// Runs the Khronos glTF-Validator over glTF/GLB files: `node validate.js [--json] FILE...`; exit 0 no errors, 1 errors, 2 usage/IO.
'use strict';

const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const kSeverityError = 0;
const usage = 'usage: node validate.js [--json] FILE [FILE...]\n' +
    '  prints "FILE: N errors, N warnings" and each error; --json prints the full reports instead\n' +
    '  exit codes: 0 no errors, 1 some file has errors, 2 usage or I/O problem\n';

function loadExternal(file, uri) {
  // The validator passes URIs as written in the asset (percent-encoded), relative to the asset.
  const target = path.resolve(path.dirname(file), decodeURIComponent(uri));
  return fs.promises.readFile(target).then((data) => new Uint8Array(data));
}

function validateBytes(file, bytes) {
  return validator.validateBytes(bytes, {
    uri: file,
    maxIssues: 0, // unlimited, so the counts are the real ones
    writeTimestamp: false, // keeps --json output deterministic
    externalResourceFunction: (uri) => loadExternal(file, uri),
  });
}

function printSummary(out, file, report) {
  const issues = report.issues;
  out.write(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings\n`);
  for (const m of issues.messages) {
    if (m.severity !== kSeverityError) continue;
    const where = m.pointer !== undefined ? m.pointer : `@${m.offset}`;
    out.write(`  ${where}: ${m.message} (${m.code})\n`);
  }
}

async function main(args) {
  const json = args.includes('--json');
  const files = args.filter((a) => a !== '--json');
  if (args.includes('-h') || args.includes('--help')) {
    process.stdout.write(usage);
    return 0;
  }
  if (files.length === 0 || files.some((f) => f.startsWith('-'))) {
    process.stderr.write(usage);
    return 2;
  }
  let status = 0;
  const reports = [];
  // With --json, stdout holds only the JSON array and the summaries go to stderr.
  const summaryOut = json ? process.stderr : process.stdout;
  for (const file of files) {
    let bytes;
    try {
      bytes = new Uint8Array(fs.readFileSync(file));
    } catch (err) {
      process.stderr.write(`validate.js: error: ${file}: ${err.message}\n`);
      status = 2;
      continue;
    }
    let report;
    try {
      report = await validateBytes(file, bytes);
    } catch (err) {
      // The validator rejects (with a string) only when the bytes are neither glTF JSON nor GLB.
      process.stderr.write(`validate.js: error: ${file}: ${err}\n`);
      status = Math.max(status, 1);
      continue;
    }
    reports.push(report);
    printSummary(summaryOut, file, report);
    if (report.issues.numErrors > 0) status = Math.max(status, 1);
  }
  if (json) process.stdout.write(JSON.stringify(reports, null, 2) + '\n');
  return status;
}

main(process.argv.slice(2)).then((code) => { process.exitCode = code; });
