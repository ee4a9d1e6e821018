// Screenshot a rerun recording as a reviewer first sees it: the 0.36 web viewer
// (served by `rerun --serve-web`) in headless Chromium.
// Usage: node tools/screenshot-rrd.mjs URL OUT.png [wait_ms]
// Writes OUT.png and OUT.log (every console error and warning of the page).
// Exit 3 when the viewer logged an error that is not about the headless
// environment itself (no GPU, no favicon, no network beyond this machine):
// such an error is about the recording (see tools/viewer-errors.mjs).
// Setup: tools/screenshot-setup.sh (Debian's chromium, playwright-core from tools/package.json).
import { chromium } from 'playwright-core';
import { writeFileSync } from 'node:fs';
import { CHROMIUM, watchViewer } from './viewer-errors.mjs';

const [url, out, waitMs = '15000'] = process.argv.slice(2);
const browser = await chromium.launch(CHROMIUM);
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
const verdict = watchViewer(page);
await page.goto(url);
await page.waitForTimeout(Number(waitMs));
await page.screenshot({ path: out });
await browser.close();

const { log, errors } = verdict();
writeFileSync(out.replace(/\.png$/, '') + '.log', log.join('\n') + (log.length ? '\n' : ''));
for (const e of errors) console.error(e);
process.exit(errors.length ? 3 : 0);
