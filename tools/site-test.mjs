// The report's site in a real browser (headless Chromium), as a reviewer
// opens it: every page of RESULTS/site/, as files or through `turret serve`.
//   node tools/site-test.mjs RESULTS SHOTS             the pages as files
//   node tools/site-test.mjs RESULTS SHOTS BASE_URL    through the server at BASE_URL,
//                                                      and one recording in its viewer
// Checks, on every page: no console error, every image decodes
// (naturalWidth > 0), every internal link (and its #fragment) resolves. On
// the index: the ledger's status filter shows as many rows as claims.csv has
// with that status, by the select and by the address (#status=...). Served:
// a stage page's "open the recording" opens the viewer, which fetches the
// recording and logs no error about it. Writes screenshots of the index and
// two stage pages to SHOTS. Exit 1 on any failed check.
// Setup: tools/screenshot-setup.sh. Used by tools/site-test.sh.
import { chromium } from 'playwright-core';
import { existsSync, mkdirSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { CHROMIUM, watchViewer } from './viewer-errors.mjs';

const [results, shots, base] = process.argv.slice(2);
if (!results || !shots) {
  console.error('usage: node tools/site-test.mjs RESULTS SHOTS [BASE_URL]');
  process.exit(2);
}
const served = Boolean(base);
const mode = served ? 'served' : 'files';
const siteDir = join(results, 'site');
const SHOT_PAGES = (process.env.SITE_TEST_PAGES ?? 'index.html,one-drone.html,attack-sim.html').split(',');
const RECORDING_PAGE = process.env.SITE_TEST_RECORDING ?? 'one-drone.html';
const WAIT_MS = Number(process.env.WAIT_MS ?? 15000);
mkdirSync(shots, { recursive: true });

let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) passed += 1; else failed += 1;
  console.log(`${ok ? 'ok    ' : 'FAILED'} [${mode}] ${what}`);
}

const pageUrl = (name) => (served ? new URL(`site/${name}`, base).href
  : pathToFileURL(join(siteDir, name)).href);
const isInternal = (u) => (served ? new URL(u).origin === new URL(base).origin : u.startsWith('file:'));

const browser = await chromium.launch(CHROMIUM);
const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
// A loaded 2-core machine renders the largest figures slowly.
context.setDefaultTimeout(60000);
context.setDefaultNavigationTimeout(90000);

// The text of an internal resource (null if it does not resolve), cached.
const bodies = new Map();
async function fetchText(u) {
  if (bodies.has(u)) return bodies.get(u);
  let text = null;
  if (served) {
    const r = await context.request.get(u);
    text = r.ok() ? await r.text() : null;
  } else {
    const p = fileURLToPath(u);
    text = existsSync(p) ? readFileSync(p, 'latin1') : null;
  }
  bodies.set(u, text);
  return text;
}

// A fragment names an element's id, or (on the index) a ledger filter
// `key=value&...` whose keys are filters of the page with such an option.
function fragmentResolves(html, frag) {
  if (!frag.includes('=')) return html.includes(`id="${frag}"`);
  return [...new URLSearchParams(frag)].every(([k, v]) => html.includes(`data-filter="${k}"`)
    && (k === 'text' || html.includes(`<option value="${v}"`)));
}

async function checkPage(name) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  const pending = new Set();
  page.on('request', (r) => pending.add(r.url()));
  page.on('requestfinished', (r) => pending.delete(r.url()));
  page.on('requestfailed', (r) => pending.delete(r.url()));
  try {
    await page.goto(pageUrl(name), { waitUntil: 'load' });
  } catch (e) {
    check(false, `${name}: loads (${e.message.split('\n')[0]}; still loading: ${[...pending].join(', ')})`);
    return page;
  }
  await page.waitForTimeout(300); // the script's fetch of /serve.json, when served
  const images = await page.$$eval('img', (imgs) => imgs.map((i) => ({
    src: i.currentSrc || i.src, ok: i.complete && i.naturalWidth > 0,
  })));
  const bad = images.filter((i) => !i.ok).map((i) => i.src);
  check(bad.length === 0, `${name}: ${images.length} image(s) decode${bad.length ? `; not: ${bad.join(', ')}` : ''}`);

  const urls = await page.$$eval('a[href], link[href], script[src], img[src]',
    (els) => els.map((e) => e.href || e.src));
  const internal = [...new Set(urls.filter(isInternal))];
  const broken = [];
  for (const u of internal) {
    const [file, frag] = u.split('#');
    const text = await fetchText(file);
    if (text === null) { broken.push(u); continue; }
    if (frag && file.endsWith('.html') && !fragmentResolves(text, decodeURIComponent(frag))) broken.push(u);
  }
  check(broken.length === 0,
    `${name}: ${internal.length} internal link(s) resolve${broken.length ? `; broken: ${broken.join(', ')}` : ''}`);
  const ids = await page.$$eval('[id]', (els) => els.map((e) => e.id));
  const twice = [...new Set(ids.filter((id, i) => ids.indexOf(id) !== i))];
  check(twice.length === 0, `${name}: ${ids.length} ids, each once${twice.length ? `; repeated: ${twice.join(', ')}` : ''}`);
  check(errors.length === 0, `${name}: no console error${errors.length ? `; got: ${errors.join(' | ')}` : ''}`);
  return page;
}

// claims.csv parsed independently of the site (RFC 4180 quoting).
function parseCsv(text) {
  const rows = [];
  let row = []; let cell = ''; let quoted = false;
  for (let i = 0; i < text.length; i += 1) {
    const ch = text[i];
    if (quoted) {
      if (ch === '"' && text[i + 1] === '"') { cell += '"'; i += 1; }
      else if (ch === '"') quoted = false;
      else cell += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') { row.push(cell); cell = ''; }
    else if (ch === '\n') { row.push(cell); rows.push(row); row = []; cell = ''; }
    else if (ch !== '\r') cell += ch;
  }
  if (cell || row.length) { row.push(cell); rows.push(row); }
  const [header, ...data] = rows;
  return data.map((r) => Object.fromEntries(header.map((h, i) => [h, r[i]])));
}

async function checkFilter(page) {
  const claims = parseCsv(readFileSync(join(results, 'claims.csv'), 'utf8'));
  const counts = {};
  for (const c of claims) counts[c.status] = (counts[c.status] ?? 0) + 1;
  const status = counts.deviates ? 'deviates'
    : Object.keys(counts).find((s) => counts[s] < claims.length) ?? Object.keys(counts)[0];
  const want = counts[status];
  const shown = async () => ({
    count: Number(await page.$eval('#ledger-count', (e) => e.dataset.shown)),
    rows: await page.$$eval('#ledger-table tbody tr', (rs) => rs.filter((r) => !r.hidden).length),
  });
  await page.selectOption('select[data-filter="status"]', status);
  const bySelect = await shown();
  check(bySelect.count === want && bySelect.rows === want,
    `index.html: status filter "${status}" shows ${bySelect.rows} row(s) (count says ${bySelect.count}); claims.csv has ${want}`);
  await page.goto(`${pageUrl('index.html')}#status=${status}`);
  await page.reload();
  const byHash = await shown();
  check(byHash.rows === want, `index.html#status=${status} shows ${byHash.rows} row(s); claims.csv has ${want}`);
  // Every count of the summary, followed, shows that many rows.
  const wrong = await page.$$eval('table.summary a[href^="#"]', async (links) => {
    const out = [];
    for (const a of links) {
      const href = a.getAttribute('href');
      if (location.hash !== href) {
        const changed = new Promise((ok) => { window.addEventListener('hashchange', ok, { once: true }); });
        location.hash = href;
        await changed;
      }
      const rows = document.querySelectorAll('#ledger-table tbody tr:not([hidden])').length;
      if (String(rows) !== a.textContent.trim()) out.push(`${a.getAttribute('href')}: ${rows} rows for count ${a.textContent}`);
    }
    return [out, links.length];
  });
  check(wrong[0].length === 0, `index.html: each of the summary's ${wrong[1]} counts, followed, shows that many rows${wrong[0].length ? `; not: ${wrong[0].join(', ')}` : ''}`);
  await page.click('#ledger-reset');
  const all = await shown();
  check(all.rows === claims.length, `index.html: "show all" shows ${all.rows} of ${claims.length} claims`);
  // Sorting by claim id, twice: ascending, then descending.
  const ids = async () => page.$$eval('#ledger-table tbody tr td.c-claim-id', (tds) => tds.map((t) => t.dataset.sort));
  const byId = (a, b) => a.localeCompare(b, undefined, { numeric: true });
  await page.click('#ledger-table thead th:first-child button');
  const up = await ids();
  await page.click('#ledger-table thead th:first-child button');
  const down = await ids();
  check(JSON.stringify(up) === JSON.stringify(up.slice().sort(byId))
    && JSON.stringify(down) === JSON.stringify(up.slice().reverse()),
  'index.html: sorting by claim id orders the rows, a second click reverses them');
}

async function checkRecording() {
  const page = await context.newPage();
  await page.goto(pageUrl(RECORDING_PAGE), { waitUntil: 'load' });
  const link = page.locator('a.open-recording');
  try {
    await link.waitFor({ state: 'visible', timeout: 10000 });
  } catch {
    const why = await page.$eval('.viewer-status', (e) => e.textContent);
    check(false, `${RECORDING_PAGE}: "open the recording" is offered (the page says: ${why})`);
    return;
  }
  const href = await link.getAttribute('href');
  const rrd = new URL(await link.getAttribute('data-rrd'), page.url()).href;
  check(href.includes(encodeURIComponent(rrd)), `${RECORDING_PAGE}: the viewer link names ${rrd}`);
  const viewer = await context.newPage();
  const verdict = watchViewer(viewer);
  let fetched = null;
  viewer.on('requestfinished', async (r) => {
    if (r.url() === rrd) fetched = (await r.response())?.status() ?? null;
  });
  await viewer.goto(href);
  await viewer.waitForTimeout(WAIT_MS);
  await viewer.screenshot({ path: join(shots, 'viewer.png') });
  const { errors } = verdict();
  check(fetched === 200, `viewer fetched ${rrd} (HTTP ${fetched})`);
  check(errors.length === 0, `viewer: no error about the recording${errors.length ? `; got: ${errors.join(' | ')}` : ''}`);
}

const pages = readdirSync(siteDir).filter((f) => f.endsWith('.html')).sort();
check(pages.includes('index.html'), `${siteDir} holds index.html and ${pages.length - 1} other page(s)`);
for (const name of pages) {
  const page = await checkPage(name);
  if (name === 'index.html') await checkFilter(page);
  if (SHOT_PAGES.includes(name)) {
    const stem = name.replace(/\.html$/, '');
    await page.goto(pageUrl(name), { waitUntil: 'load' });
    await page.screenshot({ path: join(shots, `${stem}-${mode}.png`) });
    await page.screenshot({ path: join(shots, `${stem}-${mode}-full.png`), fullPage: true });
  }
  await page.close();
}
if (served) await checkRecording();
await browser.close();
console.log(`site-test [${mode}]: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
