// fbpack serve: fills each page from the JSON API under /api/ and keeps it live by
// polling. Every value is put into the page as text (textContent), never as markup.

const POLL_MS = 1500;
const body = document.body;
const view = body.dataset.view;
const live = document.getElementById('live');

function el(tag, props = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const kid of kids) e.append(kid instanceof Node ? kid : document.createTextNode(String(kid)));
  return e;
}

const fixed = (x, d) => (x === null || x === undefined ? '–' : Number(x).toFixed(d));
function pm(st, d) {
  if (!st) return '–';
  return st.sem === null ? st.mean.toFixed(d) : `${st.mean.toFixed(d)} ± ${st.sem.toFixed(d)}`;
}
function duration(s) {
  if (s === null || s === undefined) return '–';
  s = Math.round(s);
  if (s < 60) return `${s} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(s % 60).padStart(2, '0')} s`;
  const h = Math.floor(m / 60);
  if (h < 48) return `${h} h ${String(m % 60).padStart(2, '0')} min`;
  return `${Math.floor(h / 24)} d ${h % 24} h`;
}
const keyText = (v) => (v === null || v === undefined ? '–' : String(v));
const utc = (t) => (t ? new Date(t * 1000).toISOString().replace('T', ' ').slice(0, 19) + ' UTC' : '–');
const studyUrl = (name) => '/study/' + encodeURIComponent(name);
const jobUrl = (id) => '/job/' + encodeURIComponent(id);

async function getJSON(url) {
  const r = await fetch(url, { cache: 'no-store' });
  const text = await r.text();
  let v;
  try {
    v = JSON.parse(text);
  } catch {
    throw new Error(`${url} answered ${r.status}: ${text.slice(0, 200)}`);
  }
  if (!r.ok) {
    const e = new Error(v.error || `${url} answered ${r.status}`);
    e.status = r.status;
    throw e;
  }
  return v;
}

function setLive(ok, msg) {
  live.textContent = msg;
  live.className = ok ? 'live ok' : 'live down';
}

// Calls `fn` now and every POLL_MS until it returns false; a failed call is shown and
// retried (the server may restart), a 404 stops (the study or job is gone).
function poll(fn) {
  const tick = async () => {
    let again = true;
    try {
      again = (await fn()) !== false;
      setLive(true, again ? `live · updated ${new Date().toLocaleTimeString()}` : 'final');
    } catch (e) {
      setLive(false, `not updated: ${e.message}`);
      if (e.status === 404) again = false;
    }
    if (again) setTimeout(tick, POLL_MS);
  };
  tick();
}

function progressBar(s) {
  const bar = el('div', {
    class: 'bar',
    title: `${s.done} done, ${s.running} running, ${s.failed} failed, ${s.pending} pending, of ${s.total}`,
  });
  for (const k of ['done', 'running', 'failed']) {
    const seg = el('span', { class: k });
    seg.style.width = `${s.total ? (100 * s[k]) / s.total : 0}%`;
    bar.append(seg);
  }
  return bar;
}

function eta(s) {
  if (s.pending + s.running === 0) return s.total ? 'finished' : '–';
  if (s.eta_seconds === null) return 'not running';
  return duration(s.eta_seconds);
}

function countCells(s) {
  return [
    el('td', { class: 'progress' }, progressBar(s)),
    el('td', { class: 'num done', text: s.done }),
    el('td', { class: 'num running', text: s.running }),
    el('td', { class: 'num pending', text: s.pending }),
    el('td', { class: 'num failed', text: s.failed }),
    el('td', { class: 'num total', text: s.total }),
    el('td', { class: 'num cpu', text: fixed(s.cpu_seconds_done, 1) }),
    el('td', { class: 'num eta', text: eta(s) }),
  ];
}

function setRows(table, rows) {
  table.querySelector('tbody').replaceChildren(...rows);
}

function setHead(table, names) {
  table.querySelector('thead').replaceChildren(el('tr', {}, ...names.map((n) => el('th', { text: n }))));
}

// --- the studies ---------------------------------------------------------------------

function studiesView() {
  const table = document.getElementById('studies');
  poll(async () => {
    const d = await getJSON('/api/studies');
    setRows(
      table,
      d.studies.map((s) =>
        el(
          'tr',
          { 'data-study': s.name },
          el('td', { class: 'name' }, el('a', { href: studyUrl(s.name), text: s.name })),
          el('td', { class: 'description', text: s.description }),
          ...countCells(s),
        ),
      ),
    );
    document.getElementById('empty').hidden = d.studies.length > 0;
  });
}

// --- a study -------------------------------------------------------------------------

function paramsText(p, keys) {
  return keys.map((k) => `${k}=${keyText(p[k])}`).join(' ');
}

function studyView() {
  const name = body.dataset.study;
  const figure = body.dataset.figure;
  const qs = new URLSearchParams();
  if (body.dataset.by) qs.set('by', body.dataset.by);
  if (body.dataset.where) qs.set('where', body.dataset.where);
  const img = document.getElementById('figure');
  const figErr = document.getElementById('figure-error');
  let figureVersion = null;
  let objectUrl = null;

  async function loadFigure(version) {
    const url = `${studyUrl(name)}/figure.svg?figure=${encodeURIComponent(figure)}&v=${version}`;
    const r = await fetch(url, { cache: 'no-store' });
    if (!r.ok) {
      figErr.textContent = await r.text();
      figErr.hidden = false;
      img.hidden = true;
      img.dataset.version = '';
      return;
    }
    const blob = await r.blob();
    const next = URL.createObjectURL(blob);
    img.onload = () => {
      img.dataset.version = String(version);
      if (objectUrl) URL.revokeObjectURL(objectUrl);
      objectUrl = next;
    };
    img.src = next;
    img.hidden = false;
    figErr.hidden = true;
  }

  poll(async () => {
    const d = await getJSON(`/api/study/${encodeURIComponent(name)}?${qs}`);
    const s = d.study;
    document.getElementById('description').textContent = s.description;
    setRows(document.getElementById('summary'), [el('tr', {}, ...countCells(s))]);

    const tabs = document.getElementById('figures');
    tabs.replaceChildren(
      ...d.figures.map((f) => {
        const q = new URLSearchParams(qs);
        q.set('figure', f.name);
        return el('a', {
          href: `${studyUrl(name)}?${q}`,
          class: f.name === figure ? 'tab active' : 'tab',
          title: f.description,
          text: f.name,
        });
      }),
    );
    const version = s.done * 1e6 + Math.round(s.cpu_seconds_done * 1000) % 1e6;
    if (version !== figureVersion) {
      figureVersion = version;
      await loadFigure(s.done);
    }

    const t = d.table;
    const table = document.getElementById('table');
    setHead(table, [...t.by, 'count', 'φ (mean ± se)', 'S (mean ± se)', 'iterations', 'CPU s / job']);
    setRows(
      table,
      t.rows.map((r) =>
        el(
          'tr',
          {},
          ...t.by.map((k) => el('td', { class: 'num key', 'data-key': k, text: keyText(r[k]) })),
          el('td', { class: 'num count', text: r.count }),
          el('td', { class: 'num phi', text: pm(r.phi, 5) }),
          el('td', { class: 'num s', text: pm(r.s, 4) }),
          el('td', { class: 'num', text: fixed(r.iterations_mean, 0) }),
          el('td', { class: 'num', text: fixed(r.cpu_seconds_mean, 3) }),
        ),
      ),
    );
    document.getElementById('table-empty').hidden = t.rows.length > 0;

    const keys = [...d.grid, 'seed'];
    const running = d.running;
    setRows(
      document.getElementById('running'),
      running.map((j) =>
        el(
          'tr',
          { 'data-job': j.id },
          el('td', {}, el('a', { href: jobUrl(j.id), text: j.id.slice(0, 12) })),
          el('td', { text: paramsText(j.params, keys) }),
          el('td', { class: 'num iteration', text: keyText(j.iteration) }),
          el('td', { class: 'num eta-act', text: fixed(j.eta_act, 5) }),
          el('td', { class: 'num', text: j.age_seconds === null ? '–' : `${Math.round(j.age_seconds)} s ago` }),
          el('td', { text: keyText(j.runner) }),
        ),
      ),
    );
    document.getElementById('running-empty').hidden = running.length > 0;

    const jobs = document.getElementById('jobs');
    setHead(jobs, ['job', 'status', ...keys, 'φ', 'S', 'CPU s']);
    setRows(
      jobs,
      d.jobs.map((j) =>
        el(
          'tr',
          { 'data-job': j.id, class: j.status },
          el('td', {}, el('a', { href: jobUrl(j.id), text: j.id.slice(0, 12) })),
          el('td', { class: 'status', text: j.status, title: j.error || undefined }),
          ...keys.map((k) => el('td', { class: 'num', text: keyText(j.params[k]) })),
          el('td', { class: 'num', text: fixed(j.phi, 5) }),
          el('td', { class: 'num', text: fixed(j.nematic_s, 4) }),
          el('td', { class: 'num', text: fixed(j.cpu_seconds, 2) }),
        ),
      ),
    );
    const more = document.getElementById('jobs-more');
    more.textContent = `${d.jobs.length} of ${d.jobs_total} jobs listed (running and failed first); fbpack export --study ${name} lists them all.`;
    more.hidden = d.jobs.length === d.jobs_total;
  });
}

// --- a job ---------------------------------------------------------------------------

function kvRows(pairs) {
  return pairs.map(([k, v]) => el('tr', { 'data-key': k }, el('th', { text: k }), el('td', { text: v })));
}

function jobView() {
  const id = body.dataset.job;
  let loaded = false;
  poll(async () => {
    const d = await getJSON(`/api/job/${encodeURIComponent(id)}`);
    const status = document.getElementById('status');
    status.textContent = d.status;
    status.className = `status ${d.status}`;
    const studies = document.getElementById('studies-of');
    studies.replaceChildren(
      d.studies.length ? 'in ' : 'in no study',
      ...d.studies.flatMap((s, i) => [i ? ', ' : '', el('a', { href: studyUrl(s), text: s })]),
    );
    const err = document.getElementById('error-message');
    err.textContent = d.error || '';
    err.hidden = !d.error;
    const p = JSON.parse(d.canonical);
    const names = Object.keys(p).filter((k) => k !== 'format');
    setRows(document.getElementById('params'), kvRows(names.map((k) => [k, keyText(p[k])])));

    const r = d.result;
    const rows = [['attempts', d.attempts]];
    if (r) {
      rows.unshift(
        ['phi', fixed(r.phi, 6)],
        ['S', fixed(r.nematic_s, 5)],
        ['iterations', r.iterations],
        ['contraction iterations', r.contraction_iterations],
        ['phi after the contraction', fixed(r.phi_contraction, 6)],
        ['CPU s', fixed(r.cpu_seconds, 3)],
        ['wall s', fixed(r.wall_seconds, 3)],
      );
      rows.push(['host', r.host], ['fbpack', r.fbpack_version], ['started', utc(r.started_at)], ['finished', utc(r.finished_at)]);
    } else if (d.status === 'running') {
      rows.unshift(
        ['iteration', keyText(d.iteration)],
        ['η_act', fixed(d.eta_act, 5)],
        ['reported', d.age_seconds === null ? '–' : `${Math.round(d.age_seconds)} s ago`],
        ['runner', keyText(d.runner)],
      );
    }
    setRows(document.getElementById('result'), kvRows(rows));
    const none = document.getElementById('result-none');
    none.textContent = r ? '' : `No result yet: the job is ${d.status}.`;
    none.hidden = !!r;

    if (d.status === 'done' && !loaded) {
      loaded = true;
      await Promise.all([loadHistory(id), loadPacking(id)]);
    }
    if (d.status !== 'done') {
      document.getElementById('viewer-note').textContent = 'The packing is shown when the job finishes.';
      document.getElementById('viewer-note').hidden = false;
    }
    return d.status !== 'done' && d.status !== 'failed';
  });
}

async function loadHistory(id) {
  const img = document.getElementById('history');
  const note = document.getElementById('history-note');
  const r = await fetch(`${jobUrl(id)}/history.svg`, { cache: 'no-store' });
  if (!r.ok) {
    note.textContent = await r.text();
    note.hidden = false;
    return;
  }
  img.onload = () => {
    img.dataset.loaded = '1';
  };
  img.src = URL.createObjectURL(await r.blob());
  img.hidden = false;
}

async function loadPacking(id) {
  const canvas = document.getElementById('viewer');
  const note = document.getElementById('viewer-note');
  try {
    const [packing, viewer] = await Promise.all([
      getJSON(`/api/job/${encodeURIComponent(id)}/packing`),
      import('/assets/viewer.js'),
    ]);
    const v = viewer.createViewer(canvas, packing, document.getElementById('legend'));
    const colour = document.getElementById('colour');
    colour.onchange = () => v.setColour(colour.value);
    document.getElementById('reset').onclick = () => v.reset();
    note.hidden = true;
  } catch (e) {
    note.textContent = `The 3D view cannot be shown: ${e.message}`;
    note.hidden = false;
    canvas.dataset.error = e.message;
  }
}

if (view === 'studies') studiesView();
else if (view === 'study') studyView();
else if (view === 'job') jobView();
else if (live) live.textContent = '';
