// Screenshot a rerun recording as a reviewer would first see it: the 0.36 web
// viewer (served by `rerun --serve-web`) in headless Chromium.
// Usage: node tools/screenshot-rrd.mjs URL OUT.png [wait_ms]
// Needs: npm install playwright-core; Debian's chromium at /usr/bin/chromium.
import { chromium } from 'playwright-core';

const [url, out, waitMs = '15000'] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
page.on('console', (m) => { if (m.type() === 'error') console.error('console:', m.text()); });
await page.goto(url);
await page.waitForTimeout(Number(waitMs));
await page.screenshot({ path: out });
await browser.close();
