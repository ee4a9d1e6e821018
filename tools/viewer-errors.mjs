// Which console messages of the rerun web viewer are about the recording, and
// which only about the headless browser it runs in. Shared by
// tools/screenshot-rrd.mjs and tools/site-test.mjs.

// Messages a correct recording also produces in a headless browser without a GPU.
const ENVIRONMENT = [
  /webgpu/i, /webgl/i, /gpu/i, /adapter/i, /swiftshader/i, /favicon/i,
  /Failed to load resource.*404/i, /AudioContext/i,
];
// The viewer also reaches for hosts on the internet (which this machine may
// not reach); only a failed request to the local server that serves the
// recording is about the recording.
const LOCAL = /^[a-z+]+:\/\/(127\.0\.0\.1|localhost)[:/]/;
const NETWORK = [/Failed to load resource/i, /Failed to fetch/i];

// Starts recording `page`'s console errors and warnings and failed requests;
// returns a function giving { log, errors } once the page has done its work,
// where `errors` are those about the recording.
export function watchViewer(page) {
  const log = [];
  const failed = [];
  page.on('requestfailed', (r) => failed.push(r.url()));
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') log.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => log.push(`error: ${e.message}`));
  return () => {
    const all = log.slice();
    const localFailures = failed.filter((u) => LOCAL.test(u));
    for (const u of localFailures) all.push(`error: request to the recording's server failed: ${u}`);
    const offline = localFailures.length === 0;
    const errors = all.filter((l) => l.startsWith('error:')
      && !ENVIRONMENT.some((re) => re.test(l))
      && !(offline && NETWORK.some((re) => re.test(l))));
    return { log: all, errors };
  };
}

// Chromium as the screenshot setup installs it, headless, with software GL.
export const CHROMIUM = {
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
};
