// What the browser tests (test_*_page.js) share: where the binary and chromium are, a check
// that counts, and processes started on 127.0.0.1 and awaited until they say they are ready.
// Environment: BUOYPLAN (the binary), SOURCE_DIR; CHROMIUM (default /usr/bin/chromium).
'use strict';

const { spawn } = require('node:child_process');
const net = require('node:net');
const path = require('node:path');

const SOURCE_DIR = process.env.SOURCE_DIR || path.resolve(__dirname, '..', '..');
const BUOYPLAN = process.env.BUOYPLAN || path.join(SOURCE_DIR, 'build', 'buoyplan');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const HOST = '127.0.0.1';

// check(condition, what, detail) prints ok or FAIL (with the detail) and counts;
// checks.passed and checks.failed are the counts.
const checks = { passed: 0, failed: 0 };
function check(condition, what, detail = '') {
  if (condition) {
    checks.passed += 1;
    console.log(`ok   ${what}`);
  } else {
    checks.failed += 1;
    console.log(`FAIL ${what}${detail ? `\n     ${String(detail).slice(0, 1500)}` : ''}`);
  }
  return condition;
}

function freePort() {
  return new Promise((resolve, reject) => {
    const server = net.createServer();
    server.listen(0, HOST, () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
    server.on('error', reject);
  });
}

// Starts a process and resolves once a line of its output matches `ready` (with the match).
function start(command, args, ready, what) {
  return new Promise((resolve, reject) => {
    const child = spawn(command, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    let output = '';
    const timer = setTimeout(() => reject(new Error(`${what} did not start:\n${output}`)), 20000);
    const read = (chunk) => {
      output += chunk;
      const match = output.match(ready);
      if (match) {
        clearTimeout(timer);
        resolve({ child, match });
      }
    };
    child.stdout.on('data', read);
    child.stderr.on('data', read);
    child.on('exit', (code) => reject(new Error(`${what} exited ${code}:\n${output}`)));
  });
}

// `buoyplan serve` on a free port of 127.0.0.1 with these options: {child, base}.
async function startServer(options) {
  const { child, match } = await start(BUOYPLAN, ['serve', '--host', HOST, '--port', '0',
    ...options], /listening .*port=(\d+)/, 'buoyplan serve');
  return { child, base: `http://${HOST}:${match[1]}` };
}

module.exports = { SOURCE_DIR, BUOYPLAN, CHROMIUM, HOST, checks, check, freePort, start,
                   startServer };
