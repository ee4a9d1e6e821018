// turret-repro report site: the ledger's filters and sorting (index.html) and
// the "open the recording" link of a stage page when `turret serve` serves it.
// No dependencies, no network beyond the server that serves the page.
'use strict';

(function ledger() {
  const table = document.getElementById('ledger-table');
  if (!table) return;
  const body = table.tBodies[0];
  const rows = Array.from(body.rows);
  const selects = Array.from(document.querySelectorAll('#ledger-filters select[data-filter]'));
  const search = document.querySelector('#ledger-filters input[data-filter="text"]');
  const count = document.getElementById('ledger-count');

  function apply() {
    const want = selects.map((s) => [s.dataset.filter, s.value]).filter(([, v]) => v !== '');
    const words = search.value.toLowerCase().split(/\s+/).filter(Boolean);
    let shown = 0;
    for (const r of rows) {
      const ok = want.every(([k, v]) => r.dataset[k] === v)
        && words.every((w) => r.textContent.toLowerCase().includes(w));
      r.hidden = !ok;
      if (ok) shown += 1;
    }
    count.textContent = `${shown} of ${rows.length} claims shown`;
    count.dataset.shown = String(shown);
  }

  // The filter lives in the address (#status=deviates&stage=one-drone), so a
  // count in the summary links to its rows and a filtered view can be shared.
  function fromHash() {
    const h = new URLSearchParams(location.hash.slice(1));
    for (const s of selects) {
      const v = h.get(s.dataset.filter) ?? '';
      s.value = Array.from(s.options).some((o) => o.value === v) ? v : '';
    }
    search.value = h.get('text') ?? '';
    apply();
    if (h.toString()) table.scrollIntoView();
  }

  function toHash() {
    const h = new URLSearchParams();
    for (const s of selects) if (s.value) h.set(s.dataset.filter, s.value);
    if (search.value) h.set('text', search.value);
    history.replaceState(null, '', h.toString() ? `#${h}` : location.pathname);
    apply();
  }

  for (const s of selects) s.addEventListener('change', toHash);
  search.addEventListener('input', toHash);
  document.getElementById('ledger-reset').addEventListener('click', () => {
    for (const s of selects) s.value = '';
    search.value = '';
    toHash();
  });
  window.addEventListener('hashchange', fromHash);

  // Sorting: numbers as numbers, text as text; a second click reverses.
  const headers = Array.from(table.tHead.rows[0].cells);
  headers.forEach((th, i) => {
    th.querySelector('button').addEventListener('click', () => {
      const dir = th.getAttribute('aria-sort') === 'ascending' ? 'descending' : 'ascending';
      headers.forEach((h) => h.removeAttribute('aria-sort'));
      th.setAttribute('aria-sort', dir);
      const key = (r) => r.cells[i].dataset.sort ?? r.cells[i].textContent.trim();
      const sorted = rows.slice().sort((a, b) => {
        const x = key(a); const y = key(b);
        const nx = parseFloat(x); const ny = parseFloat(y);
        const c = (!Number.isNaN(nx) && !Number.isNaN(ny) && nx !== ny) ? nx - ny
          : x.localeCompare(y, undefined, { numeric: true });
        return dir === 'ascending' ? c : -c;
      });
      for (const r of sorted) body.appendChild(r);
    });
  });

  fromHash();
}());

(function recording() {
  const links = document.querySelectorAll('a.open-recording[data-rrd]');
  if (!links.length || !location.protocol.startsWith('http')) return;
  // `turret serve` answers /serve.json with the viewer's address, or why
  // there is none; a plain file server has no such file.
  fetch('/serve.json')
    .then((r) => (r.ok ? r.json() : Promise.reject(new Error(`HTTP ${r.status}`))))
    .then((serve) => {
      for (const a of links) {
        const status = a.parentElement.querySelector('.viewer-status');
        if (serve.viewer) {
          const rrd = new URL(a.dataset.rrd, location.href).href;
          a.href = `${serve.viewer}/?url=${encodeURIComponent(rrd)}`;
          a.hidden = false;
          status.textContent = 'in the rerun web viewer (rerun 0.36.3), with the recording\u2019s blueprint.';
        } else {
          status.textContent = serve.why;
        }
      }
    })
    .catch(() => {});
}());
