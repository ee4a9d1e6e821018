// Screenshot a rerun recording as a reviewer first sees it: the 0.36 web viewer
// (served by `rerun --serve-web`) in headless Chromium.
// Usage: node tools/screenshot-rrd.mjs URL OUT.png [wait_ms]
// Writes OUT.png and OUT.log (every console error and warning of the page).
// Exit 3 when the viewer logged an error that is not about the headless
// environment itself (no GPU, no favicon, no network beyond this machine):
// such an error is about the recording.
// Setup: tools/screenshot-setup.sh (Debian's chromium, playwright-core from tools/package.json).
import { chromium } from 'playwright-core';
import { writeFileSync } from 'node:fs';

// Messages a correct recording also produces in a headless browser without a GPU.
const ENVIRONMENT = [
  /webgpu/i, /webgl/i, /gpu/i, /adapter/i, /swiftshader/i, /favicon/i,
  /Failed to load resource.*404/i, /AudioContext/i,
];

const [url, out, waitMs = '15000'] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
const log = [];
// Requests that failed, by URL: the viewer also reaches for hosts on the
// internet (which this machine may not reach); only a failed request to the
// local server that serves the recording is about the recording.
const failed = [];
page.on('requestfailed', (r) => failed.push(r.url()));
const LOCAL = /^[a-z+]+:\/\/(127\.0\.0\.1|localhost)[:/]/;
const NETWORK = [/Failed to load resource/i, /Failed to fetch/i];
page.on('console', (m) => {
  if (m.type() === 'error' || m.type() === 'warning') log.push(`${m.type()}: ${m.text()}`);
});
page.on('pageerror', (e) => log.push(`error: ${e.message}`));
await page.goto(url);
await page.waitForTimeout(Number(waitMs));
await page.screenshot({ path: out });
await browser.close();

const logPath = out.replace(/\.png$/, '') + '.log';
writeFileSync(logPath, log.join('\n') + (log.length ? '\n' : ''));
const localFailures = failed.filter((u) => LOCAL.test(u));
for (const u of localFailures) log.push(`error: request to the recording's server failed: ${u}`);
const offline = localFailures.length === 0;
const errors = log.filter((l) => l.startsWith('error:')
  && !ENVIRONMENT.some((re) => re.test(l))
  && !(offline && NETWORK.some((re) => re.test(l))));
for (const e of errors) console.error(e);
process.exit(errors.length ? 3 : 0);
