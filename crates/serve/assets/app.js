// fbpack serve: fills each page from the JSON API under /api/ and keeps it live by
// polling. Every value is put into the page as text (textContent), never as markup.
// A page polls every POLL_MS while something runs, every IDLE_MS when nothing does (a
// later `fbpack run` may still add jobs); the server answers an unchanged answer with
// 304 (its entity tag), and an unchanged answer is not drawn again.

const POLL_MS = 1500;
const IDLE_MS = 10000;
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

// The entity tag of the last answer of each URL polled.
const lastTag = new Map();

async function getJSON(url) {
  const r = await fetch(url, { cache: 'no-cache' });
  lastTag.set(url, r.headers.get('ETag'));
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

// `url`'s JSON, or null where it is the same answer as the last time.
async function getFresh(url) {
  const before = lastTag.get(url);
  const v = await getJSON(url);
  return before && lastTag.get(url) === before ? null : v;
}

function setLive(ok, msg) {
  live.textContent = msg;
  live.className = ok ? 'live ok' : 'live down';
}

// Calls `fn` now and again until it returns false: after the milliseconds it returns
// (POLL_MS when it returns nothing else). A failed call is shown and retried (the
// server may restart), a 404 stops (the study or job is gone).
function poll(fn) {
  const tick = async () => {
    let next = POLL_MS;
    try {
      const r = await fn();
      next = r === false ? null : typeof r === 'number' ? r : POLL_MS;
      const every = next === IDLE_MS ? ` · nothing running, checked every ${IDLE_MS / 1000} s` : '';
      setLive(true, next === null ? 'final' : `live · checked ${new Date().toLocaleTimeString()}${every}`);
    } catch (e) {
      setLive(false, `not updated: ${e.message}`);
      if (e.status === 404) next = null;
    }
    if (next !== null) setTimeout(tick, next);
  };
  tick();
}

const idle = (s) => (s.pending + s.running > 0 ? POLL_MS : IDLE_MS);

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

// `stage-NAME-…` is a stage of study NAME (the longest such name there is).
function stageOf(name, names) {
  if (!name.startsWith('stage-')) return null;
  const parents = names.filter((n) => n !== name && name.startsWith(`stage-${n}-`));
  return parents.sort((a, b) => b.length - a.length)[0] || null;
}

// The studies in their order, each figure's stages right under it.
function grouped(studies) {
  const names = studies.map((s) => s.name);
  const parent = new Map(studies.map((s) => [s.name, stageOf(s.name, names)]));
  const out = [];
  for (const s of studies) {
    if (parent.get(s.name)) continue;
    out.push(s);
    out.push(...studies.filter((t) => parent.get(t.name) === s.name));
  }
  return out.map((s) => [s, parent.get(s.name)]);
}

function studiesView() {
  const table = document.getElementById('studies');
  poll(async () => {
    const d = await getFresh('/api/studies');
    if (d === null) return table.dataset.next ? Number(table.dataset.next) : POLL_MS;
    setRows(
      table,
      grouped(d.studies).map(([s, parent]) =>
        el(
          'tr',
          { 'data-study': s.name, class: parent ? 'stage' : undefined, title: parent ? `a stage of study ${parent}` : undefined },
          el('td', { class: 'name' }, parent ? '↳ ' : '', el('a', { href: studyUrl(s.name), text: s.name })),
          el('td', { class: 'description', text: s.description }),
          ...countCells(s),
        ),
      ),
    );
    document.getElementById('empty').hidden = d.studies.length > 0;
    const busy = d.studies.some((s) => s.pending + s.running > 0);
    table.dataset.next = String(busy ? POLL_MS : IDLE_MS);
    return busy ? POLL_MS : IDLE_MS;
  });
}

// --- a study -------------------------------------------------------------------------

function paramsText(p, keys) {
  return keys.map((k) => `${k}=${keyText(p[k])}`).join(' ');
}

// A table whose rows sort by a column when its heading is clicked (again: reversed).
// `cols`: [heading, value of a row's item for sorting]; the order is kept across polls.
function sortable(table, cols, onChange) {
  const state = { col: null, dir: 1 };
  const head = () =>
    table.querySelector('thead').replaceChildren(
      el(
        'tr',
        {},
        ...cols.map(([name], i) => {
          const mark = state.col === i ? (state.dir > 0 ? ' ▲' : ' ▼') : '';
          const th = el('th', { text: name + mark, 'data-col': String(i), title: `sort by ${name}` });
          th.onclick = () => {
            state.dir = state.col === i ? -state.dir : 1;
            state.col = i;
            onChange();
          };
          return th;
        }),
      ),
    );
  const order = (items) => {
    if (state.col === null) return items;
    const key = cols[state.col][1];
    const cmp = (a, b) => {
      const x = key(a);
      const y = key(b);
      if (x === y) return 0;
      if (x === null || x === undefined) return 1;
      if (y === null || y === undefined) return -1;
      return (x < y ? -1 : 1) * state.dir;
    };
    return [...items].sort(cmp);
  };
  return { head, order };
}

// A figure as PNG: drawn from its (SVG) image onto a canvas at twice its size.
function savePng(img, name) {
  const c = document.createElement('canvas');
  c.width = img.naturalWidth * 2;
  c.height = img.naturalHeight * 2;
  const g = c.getContext('2d');
  g.fillStyle = '#fff';
  g.fillRect(0, 0, c.width, c.height);
  g.drawImage(img, 0, 0, c.width, c.height);
  c.toBlob((b) => {
    const a = el('a', { href: URL.createObjectURL(b), download: name });
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }, 'image/png');
}

function studyView() {
  const name = body.dataset.study;
  let figure = body.dataset.figure;
  const qs = new URLSearchParams();
  if (body.dataset.by) qs.set('by', body.dataset.by);
  if (body.dataset.where) qs.set('where', body.dataset.where);
  const img = document.getElementById('figure');
  const figErr = document.getElementById('figure-error');
  let figureVersion = null;
  let objectUrl = null;
  let last = null;

  const figureUrl = (version) => {
    const q = new URLSearchParams({ figure });
    if (body.dataset.where) q.set('where', body.dataset.where);
    if (version !== undefined) q.set('v', String(version));
    return `${studyUrl(name)}/figure.svg?${q}`;
  };

  async function loadFigure(version) {
    const r = await fetch(figureUrl(version), { cache: 'no-cache' });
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

  function figureLinks() {
    const links = document.getElementById('figure-links');
    const png = el('a', { href: '#', text: 'PNG' });
    png.onclick = (e) => {
      e.preventDefault();
      if (img.naturalWidth) savePng(img, `${name}-${figure}.png`);
    };
    links.replaceChildren(
      'Full size: ',
      el('a', { href: figureUrl(), target: '_blank', rel: 'noopener', text: 'SVG' }),
      ' · ',
      png,
      '.',
    );
  }

  const keysOf = (d) => [...d.grid, 'seed'];
  let keys = [];
  const jobs = document.getElementById('jobs');
  const jobCols = () => [
    ['job', (j) => j.id],
    ['status', (j) => j.status],
    ...keys.map((k) => [k, (j) => j.params[k]]),
    ['φ', (j) => j.phi],
    ['S', (j) => j.nematic_s],
    ['CPU s', (j) => j.cpu_seconds],
  ];
  let sorter = null;

  function drawJobs(d) {
    if (!sorter || keysOf(d).join() !== keys.join()) {
      keys = keysOf(d);
      sorter = sortable(jobs, jobCols(), () => last && drawJobs(last));
    }
    sorter.head();
    setRows(
      jobs,
      sorter.order(d.jobs).map((j) =>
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
  }

  poll(async () => {
    const fresh = await getFresh(`/api/study/${encodeURIComponent(name)}?${qs}`);
    if (fresh === null) return idle(last.study);
    const d = fresh;
    last = d;
    const s = d.study;
    document.getElementById('description').textContent = s.description;
    setRows(document.getElementById('summary'), [el('tr', {}, ...countCells(s))]);

    const names = d.figures.map((f) => f.name);
    if (!names.includes(figure)) {
      figure = names.includes(d.default_figure) ? d.default_figure : names[0] || null;
    }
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
    if (figure === null) {
      figErr.textContent = d.where
        ? `No figure: no finished job of this study meets ${d.where}.`
        : 'No figure yet: the study has no finished job to draw.';
      figErr.hidden = false;
      img.hidden = true;
      document.getElementById('figure-links').replaceChildren();
      figureVersion = null;
    } else {
      const version = s.done * 1e6 + (Math.round(s.cpu_seconds_done * 1000) % 1e6);
      if (version !== figureVersion) {
        figureVersion = version;
        figureLinks();
        await loadFigure(s.done);
      }
    }

    const whereNote = document.getElementById('where-note');
    whereNote.textContent = d.where
      ? `where ${d.where}: the table, the figure and the job lists show the ${d.jobs_total} jobs that meet it; the counts above are the whole study's ${d.jobs_in_study}.`
      : '';
    whereNote.hidden = !d.where;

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

    const running = d.running;
    setRows(
      document.getElementById('running'),
      running.map((j) =>
        el(
          'tr',
          { 'data-job': j.id },
          el('td', {}, el('a', { href: jobUrl(j.id), text: j.id.slice(0, 12) })),
          el('td', { text: paramsText(j.params, keysOf(d)) }),
          el('td', { class: 'num iteration', text: keyText(j.iteration) }),
          el('td', { class: 'num eta-act', text: fixed(j.eta_act, 5) }),
          el('td', { class: 'num', text: j.age_seconds === null ? '–' : `${Math.round(j.age_seconds)} s ago` }),
          el('td', { text: keyText(j.runner) }),
        ),
      ),
    );
    document.getElementById('running-empty').hidden = running.length > 0;

    drawJobs(d);
    const more = document.getElementById('jobs-more');
    more.textContent = `${d.jobs.length} of ${d.jobs_total} jobs listed (running and failed first); fbpack export --study ${name} lists them all.`;
    more.hidden = d.jobs.length === d.jobs_total;
    return idle(s);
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

    const note = document.getElementById('viewer-note');
    if (d.status === 'done' && !loaded) {
      loaded = true;
      const history = document.getElementById('history-note');
      if (!d.has_history) {
        history.textContent = 'No convergence history is stored for this job.';
        history.hidden = false;
      }
      if (!d.has_packing) {
        note.textContent =
          'This job finished, but its final packing is not stored in this database: the shipped dataset ' +
          'holds the result of every job and the packings of four of them. Run the job\'s study into a ' +
          'database of your own (fbpack run) to see its packing here.';
        note.hidden = false;
        document.getElementById('viewer').hidden = true;
        document.getElementById('viewer-controls').hidden = true;
      }
      await Promise.all([d.has_history && loadHistory(id), d.has_packing && loadPacking(id)]);
    }
    if (d.status !== 'done') {
      note.textContent =
        d.status === 'failed' ? 'A failed job has no packing.' : 'The packing is shown when the job finishes.';
      note.hidden = false;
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
