// Generated from server/static/ by server/static/embed_static.cmake; do not edit.
// Regenerate with: cmake -P server/static/embed_static.cmake
#include "server/static_assets.h"

namespace lookout::server {

std::span<const StaticAsset> static_assets() {
    static const StaticAsset kAssets[] = {
    {"app.js", R"lookout_static(// Lookout dashboard: plain JavaScript against the REST API v1 of the same server.
// Every API error is shown to the user in words (problem+json title, detail, fields).
'use strict';

const ROUND_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
const POLL_MS = 600;
const CONVERGENCE_REFRESH_MS = 2000;

const state = {
  forests: [],
  forest: null,        // the selected forest document (points with ids)
  planId: null,        // the plan shown or being polled
  pollTimer: null,
  lastConvergenceAt: 0,
  busy: false,
};

const $ = (id) => document.getElementById(id);

function el(tag, attributes = {}, ...children) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (name === 'text') node.textContent = value;
    else if (name.startsWith('on')) node.addEventListener(name.slice(2), value);
    else node.setAttribute(name, value === true ? '' : value);
  }
  for (const child of children) node.append(child);
  return node;
}

// ---- API access -----------------------------------------------------------------

class ApiError extends Error {
  constructor(title, detail = '', errors = [], status = 0) {
    super(detail ? `${title}: ${detail}` : title);
    this.title = title;
    this.detail = detail;
    this.errors = errors;
    this.status = status;
  }
}

function authHeaders() {
  const key = sessionStorage.getItem('lookout-api-key');
  return key ? { Authorization: `Bearer ${key}` } : {};
}

async function problemOf(response) {
  const type = response.headers.get('Content-Type') || '';
  let title = `${response.status} ${response.statusText || 'error'}`;
  let detail = '';
  let errors = [];
  try {
    if (type.includes('json')) {
      const problem = await response.json();
      title = problem.title || title;
      detail = problem.detail || '';
      errors = Array.isArray(problem.errors) ? problem.errors : [];
    } else {
      detail = (await response.text()).slice(0, 400);
    }
  } catch (ignored) {
    // The body was not what the header said; the status line is all we have.
  }
  return new ApiError(title, detail, errors, response.status);
}

async function api(path, { method = 'GET', body, type = 'application/json' } = {}) {
  const headers = { ...authHeaders() };
  if (body !== undefined) headers['Content-Type'] = type;
  let response;
  try {
    response = await fetch(path, { method, headers, body });
  } catch (error) {
    throw new ApiError('Cannot reach the Lookout server', `${error.message}. Is it still running?`);
  }
  if (!response.ok) throw await problemOf(response);
  return response;
}

const apiJson = async (path, options) => (await api(path, options)).json();

// ---- messages -----------------------------------------------------------------------

function showProblem(error, doing) {
  const box = $('problem');
  const title = error instanceof ApiError ? error.title : 'Something went wrong';
  $('problem-title').textContent = doing ? `${doing}: ${title}` : title;
  const detail = error instanceof ApiError ? error.detail : String(error && error.message || error);
  $('problem-detail').textContent = detail;
  $('problem-detail').hidden = !detail;
  const list = $('problem-errors');
  list.replaceChildren();
  for (const field of (error.errors || [])) {
    const where = field.pointer ? el('code', { text: field.pointer }) : 'the document';
    list.append(el('li', {}, where, ` ${field.detail}`));
  }
  box.hidden = false;
  box.scrollIntoView({ block: 'nearest' });
}

function clearProblem() { $('problem').hidden = true; }

function hint(text) { $('map-hint').textContent = text || ''; }

async function attempt(doing, action) {
  if (state.busy) return undefined;
  state.busy = true;
  try {
    clearProblem();
    return await action();
  } catch (error) {
    showProblem(error, doing);
    return undefined;
  } finally {
    state.busy = false;
  }
}

// ---- SVG views ------------------------------------------------------------------------

async function loadSvg(container, path) {
  const text = await (await api(path)).text();
  const parsed = new DOMParser().parseFromString(text, 'image/svg+xml');
  const root = parsed.documentElement;
  if (root.nodeName !== 'svg') throw new ApiError('The server sent a picture that is not SVG', path);
  const svg = document.importNode(root, true);
  container.replaceChildren(svg);
  return svg;
}

// A click on the map in forest coordinates, by the projection the SVG carries.
function coordinateOf(svg, event) {
  const point = svg.createSVGPoint();
  point.x = event.clientX;
  point.y = event.clientY;
  const local = point.matrixTransform(svg.getScreenCTM().inverse());
  const get = (name) => Number(svg.getAttribute(name));
  return {
    crs: svg.getAttribute('data-crs'),
    x: get('data-x0') + local.x / get('data-sx'),
    y: get('data-y0') - local.y / get('data-sy'),
  };
}

function showTab(which) {
  const route = which === 'route';
  $('tab-forest').setAttribute('aria-selected', String(!route));
  $('tab-route').setAttribute('aria-selected', String(route));
  $('forest-view').hidden = route;
  $('route-view').hidden = !route;
  $('edit-tools').hidden = route || !state.forest;
  if (route) hint('Hover over a sortie for its km and stops; arrows give the direction of flight.');
}

// ---- forests ----------------------------------------------------------------------------

async function refreshHealth() {
  try {
    const health = await apiJson('/v1/health');
    $('health').textContent =
      `v${health.version} · ${health.workers} workers · ${health.running} running · ${health.queue_depth} queued`;
  } catch (error) {
    $('health').textContent = error.title;
  }
}

async function refreshForests() {
  const page = await apiJson('/v1/forests?limit=200');
  state.forests = page.items;
  const list = $('forest-list');
  list.replaceChildren();
  for (const forest of state.forests) {
    const selected = state.forest && state.forest.id === forest.id;
    list.append(el('li', { class: selected ? 'selected' : null, 'data-id': forest.id },
      el('button', { type: 'button', class: 'pick', 'aria-current': selected ? 'true' : null,
                     onclick: () => attempt('Could not open the forest', () => selectForest(forest.id)) },
        el('strong', { text: forest.name }),
        el('span', { text: `${forest.point_count} points · ${forest.crs} · ${forest.rounds} rounds` })),
      el('button', { type: 'button', class: 'remove danger', title: `Delete ${forest.name}`,
                     'aria-label': `Delete forest ${forest.name}`,
                     onclick: () => deleteForest(forest) }, '×')));
  }
  $('forest-empty').hidden = state.forests.length > 0;
}

async function deleteForest(forest) {
  if (!window.confirm(`Delete forest "${forest.name}" with its points and finished plans?`)) return;
  await attempt('Could not delete the forest', async () => {
    await api(`/v1/forests/${forest.id}`, { method: 'DELETE' });
    if (state.forest && state.forest.id === forest.id) {
      state.forest = null;
      stopPolling();
      resetViews();
    }
    await refreshForests();
  });
}

function resetViews() {
  $('map-title').textContent = 'Select or create a forest';
  $('forest-view').replaceChildren();
  $('route-view').replaceChildren();
  $('convergence-view').replaceChildren();
  for (const id of ['plan-card', 'result-card', 'history-card', 'chart-card', 'edit-tools']) $(id).hidden = true;
  $('tab-route').disabled = true;
  showTab('forest');
}

async function selectForest(id, { keepPlan = false } = {}) {
  state.forest = await apiJson(`/v1/forests/${id}`);
  const forest = state.forest;
  $('map-title').textContent = `${forest.name} — ${forest.points.length} points, ${forest.rounds} rounds`;
  const svg = await loadSvg($('forest-view'), `/v1/forests/${id}/map.svg`);
  svg.addEventListener('click', onMapClick);
  $('plan-card').hidden = false;
  updateTool();
  if (!keepPlan) {
    stopPolling();
    state.planId = null;
    $('result-card').hidden = true;
    $('chart-card').hidden = true;
    $('route-view').replaceChildren();
    $('tab-route').disabled = true;
    showTab('forest');
  }
  await refreshForests();
  await refreshPlanList();
}

function documentType(text) {
  try {
    const body = JSON.parse(text);
    if (body && body.type === 'FeatureCollection') return 'application/geo+json';
  } catch (ignored) {
    // Not JSON: send it anyway; the server says what is wrong, and where.
  }
  return 'application/json';
}

async function createForest() {
  const text = $('forest-text').value.trim();
  if (!text) {
    showProblem(new ApiError('Nothing to create', 'paste a forest document or choose a file first'));
    return;
  }
  await attempt('Could not create the forest', async () => {
    const response = await api('/v1/forests', { method: 'POST', body: text, type: documentType(text) });
    const created = await response.json();
    $('forest-text').value = '';
    $('forest-file').value = '';
    $('create-details').open = false;
    hint(`Created forest ${created.name} (id ${created.id}).`);
    await selectForest(created.id);
  });
}

// ---- editing points by clicking on the map ---------------------------------------------

function currentTool() {
  const checked = document.querySelector('input[name=tool]:checked');
  return checked ? checked.value : 'none';
}

function updateTool() {
  const tool = currentTool();
  const view = $('forest-view');
  view.classList.toggle('editing', tool === 'high' || tool === 'low');
  view.classList.toggle('removing', tool === 'remove');
  $('edit-tools').hidden = !state.forest || !$('route-view').hidden;
  const hints = {
    none: 'Hover over a mark to see its name.',
    high: 'Click where the new high-level point goes (visited in every round).',
    low: 'Click where the new low-level point goes (visited once a day).',
    remove: 'Click a point to remove it.',
  };
  hint(state.forest ? hints[tool] : '');
}

function freeName(prefix) {
  const used = new Set(state.forest.points.map((p) => p.name));
  for (let n = 1; ; n += 1) if (!used.has(`${prefix}${n}`)) return `${prefix}${n}`;
}

async function onMapClick(event) {
  const tool = currentTool();
  if (!state.forest || tool === 'none') return;
  const forest = state.forest;
  if (tool === 'remove') {
    const mark = event.target.closest('g.point');
    if (!mark) return;
    const name = mark.getAttribute('data-name');
    const point = forest.points.find((p) => p.name === name);
    if (!point) return;
    await attempt(`Could not remove point ${name}`, async () => {
      await api(`/v1/forests/${forest.id}/points/${point.id}`, { method: 'DELETE' });
      await selectForest(forest.id, { keepPlan: true });
      hint(`Removed ${name}. Plan again to include the change.`);
    });
    return;
  }
  const at = coordinateOf(event.currentTarget, event);
  const typed = $('point-name').value.trim();
  const name = typed || freeName(tool === 'high' ? 'H' : 'L');
  const digits = at.crs === 'wgs84' ? 6 : 3;
  const body = { name, level: tool };
  if (at.crs === 'wgs84') {
    body.lon = Number(at.x.toFixed(digits));
    body.lat = Number(at.y.toFixed(digits));
  } else {
    body.x = Number(at.x.toFixed(digits));
    body.y = Number(at.y.toFixed(digits));
  }
  await attempt(`Could not add point ${name}`, async () => {
    await api(`/v1/forests/${forest.id}/points`, { method: 'POST', body: JSON.stringify(body) });
    $('point-name').value = '';
    await selectForest(forest.id, { keepPlan: true });
    hint(`Added ${tool} point ${name}. Plan again to include it.`);
  });
}

// ---- plans ---------------------------------------------------------------------------------

function stopPolling() {
  if (state.pollTimer) clearTimeout(state.pollTimer);
  state.pollTimer = null;
}

async function submitPlan(event) {
  event.preventDefault();
  if (!state.forest) return;
  const body = { algorithm: $('algorithm').value };
  const seed = $('seed').value.trim();
  if (seed !== '') body.seed = Number(seed);
  const limit = $('time-limit').value.trim();
  if (limit !== '') body.time_limit_s = Number(limit);
  await attempt('Could not start planning', async () => {
    const response = await api(`/v1/forests/${state.forest.id}/plans`, { method: 'POST', body: JSON.stringify(body) });
    const plan = await response.json();
    const location = response.headers.get('Location') || `/v1/plans/${plan.id}`;
    $('result-card').hidden = true;
    startPolling(plan.id, location);
    await refreshPlanList();
  });
}

function startPolling(id, location = `/v1/plans/${id}`) {
  stopPolling();
  state.planId = id;
  state.lastConvergenceAt = 0;
  $('progress').hidden = false;
  $('plan-button').disabled = true;
  $('cancel-plan').disabled = false;
  const tick = async () => {
    if (state.planId !== id) return;
    try {
      const plan = await apiJson(location);
      if (state.planId !== id) return;
      showProgress(plan);
      if (plan.status === 'queued' || plan.status === 'running') {
        if (plan.status === 'running' && Date.now() - state.lastConvergenceAt > CONVERGENCE_REFRESH_MS &&
            plan.progress.generation > 0) {
          state.lastConvergenceAt = Date.now();
          $('chart-card').hidden = false;
          loadSvg($('convergence-view'), `/v1/plans/${id}/convergence.svg`).catch(() => {});
        }
        state.pollTimer = setTimeout(tick, POLL_MS);
        return;
      }
      finishPolling();
      await showPlan(plan);
      refreshPlanList().catch(() => {});
    } catch (error) {
      finishPolling();
      showProblem(error, 'Lost track of the plan');
    }
  };
  tick();
}

function finishPolling() {
  stopPolling();
  $('plan-button').disabled = false;
  $('cancel-plan').disabled = true;
  refreshHealth();
}

function showProgress(plan) {
  const progress = plan.progress || {};
  const percent = Math.max(0, Math.min(100, Math.round(progress.percent || 0)));
  $('progress-fill').style.width = `${plan.status === 'succeeded' ? 100 : percent}%`;
  $('progress').querySelector('.bar').setAttribute('aria-valuenow', String(percent));
  const parts = [`Plan ${plan.id}: ${plan.status}`];
  if (progress.generations) parts.push(`generation ${progress.generation} of ${progress.generations}`);
  if (progress.best_km !== null && progress.best_km !== undefined) parts.push(`best ${progress.best_km.toFixed(2)} km`);
  if (plan.status === 'running') parts.push(`${percent} %`);
  $('progress-text').textContent = parts.join(' · ');
}

async function cancelPlan() {
  if (!state.planId) return;
  const id = state.planId;
  $('cancel-plan').disabled = true;
  try {
    await api(`/v1/plans/${id}`, { method: 'DELETE' });
    hint(`Asked plan ${id} to stop; a running plan keeps its best route so far.`);
  } catch (error) {
    showProblem(error, 'Could not cancel the plan');
  }
}

async function showPlan(plan) {
  state.planId = plan.id;
  showProgress(plan);
  $('progress').hidden = false;
  $('cancel-plan').disabled = true;
  if (plan.status === 'failed') {
    showProblem(new ApiError('Planning failed', plan.error || 'the server gave no reason'), `Plan ${plan.id}`);
  }
  if (!plan.result) {
    $('result-card').hidden = true;
    if (plan.status === 'cancelled') hint(`Plan ${plan.id} was cancelled before it found a route.`);
    return;
  }
  renderResult(plan);
  $('tab-route').disabled = false;
  await loadSvg($('route-view'), `/v1/plans/${plan.id}/route.svg`);
  showTab('route');
  $('chart-card').hidden = false;
  await loadSvg($('convergence-view'), `/v1/plans/${plan.id}/convergence.svg`);
}

function fileStem() {
  const name = (state.forest && state.forest.name) || 'forest';
  const stem = name.replace(/[^A-Za-z0-9._-]/g, '-');
  return /^\.*$/.test(stem) ? 'forest' : stem;
}

function renderResult(plan) {
  const result = plan.result;
  const total = $('total-km');
  total.textContent = `${result.total_km.toFixed(2)} km`;
  total.setAttribute('data-km', String(result.total_km));
  const notes = [];
  if (result.flight_minutes !== undefined) notes.push(`${Math.round(result.flight_minutes)} min flying`);
  if (plan.partial) notes.push('best so far: the run was stopped');
  notes.push(`plan ${plan.id}, ${plan.algorithm}, seed ${plan.seed}`);
  $('result-note').textContent = `(${notes.join('; ')})`;

  const body = $('rounds-body');
  body.replaceChildren();
  result.rounds.forEach((round, r) => {
    const swatch = el('span', { class: 'swatch' });
    swatch.style.background = ROUND_COLOURS[r % ROUND_COLOURS.length];
    body.append(el('tr', {},
      el('td', {}, swatch, String(r + 1)),
      el('td', { text: round.distance_km.toFixed(2) }),
      el('td', { text: `${round.sorties.length} × (${round.sorties.map((s) => s.length).join(' + ')} stops)` })));
  });

  const wgs84 = state.forest && state.forest.crs === 'wgs84';
  const missions = $('missions');
  missions.replaceChildren();
  if (wgs84) {
    const altitude = el('input', { id: 'alt-m', type: 'number', min: '1', max: '1000', step: 'any', value: '60' });
    missions.append(el('h3', { text: 'Mission files (QGroundControl)' }),
      el('label', { for: 'alt-m', text: 'Altitude above home (m)' }), altitude);
    const list = el('ul');
    const links = [];
    result.rounds.forEach((round, r) => {
      round.sorties.forEach((stops, s) => {
        const base = `/v1/plans/${plan.id}/sorties/${r + 1}/${s + 1}`;
        const planLink = el('a', { href: `${base}/mission.plan`, download: `${fileStem()}-r${r + 1}-s${s + 1}.plan`,
                                   text: '.plan' });
        const wplLink = el('a', { href: `${base}/mission.waypoints`,
                                  download: `${fileStem()}-r${r + 1}-s${s + 1}.waypoints`, text: '.waypoints' });
        links.push([planLink, `${base}/mission.plan`], [wplLink, `${base}/mission.waypoints`]);
        list.append(el('li', {}, `Round ${r + 1}, sortie ${s + 1} (${stops.length} stops): `, planLink, ' ', wplLink));
      });
    });
    altitude.addEventListener('input', () => {
      const alt = encodeURIComponent(altitude.value);
      for (const [link, path] of links) link.href = `${path}?alt_m=${alt}`;
    });
    missions.append(list);
  } else {
    missions.append(el('p', { class: 'muted',
      text: 'Mission files and KML need a wgs84 forest (lon/lat); this one is planar (km).' }));
  }

  const stem = `${fileStem()}-plan${plan.id}`;
  const downloads = [
    ['GeoJSON (sorties and stops)', `/v1/plans/${plan.id}/geojson`, `${stem}.geojson`],
    ['Route picture (SVG)', `/v1/plans/${plan.id}/route.svg`, `${stem}-route.svg`],
    ['Convergence chart (SVG)', `/v1/plans/${plan.id}/convergence.svg`, `${stem}-convergence.svg`],
    ['Plan document (JSON)', `/v1/plans/${plan.id}`, `${stem}.json`],
  ];
  if (wgs84) downloads.push(['Google Earth (KML)', `/v1/plans/${plan.id}/route.kml`, `${stem}.kml`]);
  $('downloads').replaceChildren(...downloads.map(([text, href, download]) =>
    el('li', {}, el('a', { href, download, text }))));
  $('result-card').dataset.planId = String(plan.id);
  $('result-card').hidden = false;
}

async function refreshPlanList() {
  if (!state.forest) return;
  const page = await apiJson(`/v1/forests/${state.forest.id}/plans?limit=20`);
  const list = $('plan-list');
  list.replaceChildren();
  for (const plan of page.items) {
    const best = plan.progress && plan.progress.best_km !== null && plan.progress.best_km !== undefined
      ? ` · ${plan.progress.best_km.toFixed(2)} km` : '';
    list.append(el('li', {}, el('button', {
      type: 'button', 'aria-current': plan.id === state.planId ? 'true' : null,
      onclick: () => attempt('Could not open the plan', async () => {
        const full = await apiJson(`/v1/plans/${plan.id}`);
        if (full.status === 'queued' || full.status === 'running') startPolling(full.id);
        else await showPlan(full);
      }),
    }, `#${plan.id} ${plan.algorithm} seed ${plan.seed} — ${plan.status}${best}`)));
  }
  $('history-card').hidden = page.items.length === 0;
}

// ---- start -----------------------------------------------------------------------------------

function wire() {
  $('problem-close').addEventListener('click', clearProblem);
  $('create-forest').addEventListener('click', createForest);
  $('forest-file').addEventListener('change', async () => {
    const file = $('forest-file').files[0];
    if (file) $('forest-text').value = await file.text();
  });
  $('plan-form').addEventListener('submit', submitPlan);
  $('cancel-plan').addEventListener('click', cancelPlan);
  $('tab-forest').addEventListener('click', () => { showTab('forest'); updateTool(); });
  $('tab-route').addEventListener('click', () => showTab('route'));
  for (const radio of document.querySelectorAll('input[name=tool]')) radio.addEventListener('change', updateTool);
  const key = $('api-key');
  key.value = sessionStorage.getItem('lookout-api-key') || '';
  key.addEventListener('change', () => {
    if (key.value) sessionStorage.setItem('lookout-api-key', key.value);
    else sessionStorage.removeItem('lookout-api-key');
  });
}

window.addEventListener('DOMContentLoaded', async () => {
  wire();
  refreshHealth();
  try {
    await refreshForests();
  } catch (error) {
    showProblem(error, 'Could not list the forests');
  }
});
)lookout_static"},
    {"favicon.svg", R"lookout_static(<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 32 32"><rect width="32" height="32" rx="6" fill="#2f6b3f"/><path d="M16 4 7 18h5l-4 7h16l-4-7h5z" fill="#dff0d8"/><circle cx="23" cy="9" r="3" fill="#ffd400"/></svg>
)lookout_static"},
    {"index.html", R"lookout_static(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Lookout — patrol planner</title>
<link rel="icon" href="/static/favicon.svg" type="image/svg+xml">
<link rel="stylesheet" href="/static/style.css">
<script src="/static/app.js" defer></script>
</head>
<body>
<header class="top">
  <h1><img src="/static/favicon.svg" alt="" width="24" height="24"> Lookout <span>patrol planner</span></h1>
  <p id="health" class="health" aria-live="polite">connecting…</p>
</header>

<div id="problem" class="problem" role="alert" hidden>
  <button type="button" class="close" id="problem-close" aria-label="Dismiss">×</button>
  <strong id="problem-title"></strong>
  <p id="problem-detail"></p>
  <ul id="problem-errors"></ul>
</div>

<main class="layout">
  <aside class="side">
    <section class="card c-forests" aria-labelledby="forests-heading">
      <h2 id="forests-heading">Forests</h2>
      <ul id="forest-list" class="forest-list" aria-label="Stored forests"></ul>
      <p id="forest-empty" class="muted" hidden>No forests yet: create one below.</p>
    </section>

    <section class="card c-create" aria-labelledby="create-heading">
      <details id="create-details">
        <summary><h2 id="create-heading">New forest</h2></summary>
        <p class="muted">Paste or upload a forest document (JSON, as in bench/instances) or a GeoJSON
          FeatureCollection of Point features.</p>
        <label for="forest-file">File</label>
        <input type="file" id="forest-file" accept=".json,.geojson,application/json,application/geo+json">
        <label for="forest-text">Document</label>
        <textarea id="forest-text" rows="6" spellcheck="false"
          placeholder='{"name": "my forest", "crs": "planar", "base": {"x": 0, "y": 0}, "points": []}'></textarea>
        <button type="button" id="create-forest" class="primary">Create forest</button>
      </details>
    </section>

    <section class="card c-plan" id="plan-card" aria-labelledby="plan-heading" hidden>
      <h2 id="plan-heading">Plan patrols</h2>
      <form id="plan-form" class="plan-form">
        <label for="algorithm">Algorithm</label>
        <select id="algorithm">
          <option value="memetic" selected>memetic (best plans)</option>
          <option value="msga">msga (the paper's MSGA)</option>
          <option value="ga">ga (traditional GA)</option>
          <option value="msga-mutation">msga-mutation</option>
          <option value="msga-crossover">msga-crossover</option>
          <option value="exact">exact (small forests)</option>
        </select>
        <label for="seed">Seed</label>
        <input id="seed" type="number" min="0" step="1" value="1" inputmode="numeric">
        <label for="time-limit">Time limit (s)</label>
        <input id="time-limit" type="number" min="0.1" max="600" step="any" placeholder="none" inputmode="decimal">
        <button type="submit" id="plan-button" class="primary">Plan</button>
      </form>
      <div id="progress" class="progress" hidden>
        <div class="bar" role="progressbar" aria-valuemin="0" aria-valuemax="100" aria-valuenow="0"
          aria-label="Planning progress"><span id="progress-fill"></span></div>
        <p id="progress-text" aria-live="polite"></p>
        <button type="button" id="cancel-plan">Cancel</button>
      </div>
    </section>

    <section class="card c-result" id="result-card" aria-labelledby="result-heading" hidden>
      <h2 id="result-heading">Result</h2>
      <p class="total-line">Total <strong id="total-km"></strong> <span id="result-note" class="muted"></span></p>
      <table class="rounds">
        <thead><tr><th scope="col">Round</th><th scope="col">km</th><th scope="col">Sorties (stops)</th></tr></thead>
        <tbody id="rounds-body"></tbody>
      </table>
      <div id="missions" class="missions"></div>
      <h3>Downloads</h3>
      <ul id="downloads" class="downloads"></ul>
    </section>

    <section class="card c-history" id="history-card" aria-labelledby="history-heading" hidden>
      <h2 id="history-heading">Plans of this forest</h2>
      <ul id="plan-list" class="plan-list"></ul>
    </section>

    <section class="card c-settings">
      <details>
        <summary><h2>Settings</h2></summary>
        <label for="api-key">API key (when the server asks for one)</label>
        <input id="api-key" type="password" autocomplete="off">
      </details>
    </section>
  </aside>

  <section class="main" aria-label="Maps and charts">
    <div class="card map-card">
      <div class="map-head">
        <h2 id="map-title">Select or create a forest</h2>
        <div class="tabs" role="tablist" aria-label="View">
          <button type="button" role="tab" id="tab-forest" aria-selected="true" aria-controls="forest-view">Forest</button>
          <button type="button" role="tab" id="tab-route" aria-selected="false" aria-controls="route-view" disabled>Route</button>
        </div>
      </div>
      <fieldset id="edit-tools" class="edit-tools" hidden>
        <legend>Click on the map to</legend>
        <label><input type="radio" name="tool" value="none" checked> look</label>
        <label><input type="radio" name="tool" value="high"> add a high point</label>
        <label><input type="radio" name="tool" value="low"> add a low point</label>
        <label><input type="radio" name="tool" value="remove"> remove a point</label>
        <label class="name-field">name <input id="point-name" type="text" size="8" placeholder="auto"></label>
      </fieldset>
      <div id="forest-view" class="svg-view" role="tabpanel" aria-labelledby="tab-forest"></div>
      <div id="route-view" class="svg-view" role="tabpanel" aria-labelledby="tab-route" hidden></div>
      <p id="map-hint" class="muted hint"></p>
    </div>
    <div class="card chart-card" id="chart-card" hidden>
      <h2>Convergence</h2>
      <div id="convergence-view" class="svg-view"></div>
    </div>
  </section>
</main>
</body>
</html>
)lookout_static"},
    {"style.css", R"lookout_static(/* Lookout dashboard: one page, no framework. Desktop: side panel + map; phone: stacked. */
:root {
  --ink: #1d2521;
  --muted: #5d6b63;
  --line: #d5ddd7;
  --paper: #ffffff;
  --ground: #eef2ee;
  --accent: #2f6b3f;
  --accent-ink: #ffffff;
  --danger: #a4282b;
  --radius: 8px;
  font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
  color: var(--ink);
  background: var(--ground);
}
* { box-sizing: border-box; }
/* Elements below set display; hidden must still hide them. */
[hidden] { display: none !important; }
body { margin: 0; }
h1, h2, h3 { margin: 0; }
h2 { font-size: 1rem; }
h3 { font-size: .9rem; margin-top: .8rem; }

.top {
  display: flex; align-items: center; justify-content: space-between; gap: 1rem;
  padding: .6rem 1rem; background: #1f3a2a; color: #fff;
}
.top h1 { font-size: 1.15rem; display: flex; align-items: center; gap: .4rem; }
.top h1 span { font-weight: 400; opacity: .75; }
.health { margin: 0; font-size: .8rem; opacity: .85; }

.layout {
  display: grid; grid-template-columns: 340px minmax(0, 1fr); gap: .8rem;
  padding: .8rem; align-items: start;
}
.side { display: flex; flex-direction: column; gap: .8rem; min-width: 0; }
.main { display: flex; flex-direction: column; gap: .8rem; min-width: 0; }
.card {
  background: var(--paper); border: 1px solid var(--line); border-radius: var(--radius);
  padding: .75rem .85rem;
}
details > summary { cursor: pointer; list-style: revert; }
details > summary h2 { display: inline; }
.muted { color: var(--muted); font-size: .85rem; }

label { display: block; font-size: .8rem; color: var(--muted); margin: .5rem 0 .15rem; }
input[type=text], input[type=number], input[type=password], select, textarea {
  width: 100%; font: inherit; font-size: .9rem; padding: .35rem .45rem;
  border: 1px solid var(--line); border-radius: 6px; background: #fff; color: var(--ink);
}
textarea { font-family: ui-monospace, Menlo, Consolas, monospace; font-size: .75rem; resize: vertical; }
button {
  font: inherit; font-size: .9rem; padding: .4rem .8rem; border-radius: 6px;
  border: 1px solid var(--line); background: #f7f9f7; color: var(--ink); cursor: pointer;
}
button:hover:not(:disabled) { border-color: var(--accent); }
button:disabled { opacity: .5; cursor: default; }
button.primary { background: var(--accent); border-color: var(--accent); color: var(--accent-ink); margin-top: .6rem; }
button.danger { color: var(--danger); }
:focus-visible { outline: 2px solid #2b7de9; outline-offset: 1px; }

.forest-list { list-style: none; margin: .5rem 0 0; padding: 0; max-height: 240px; overflow-y: auto; }
.forest-list li { display: flex; gap: .3rem; align-items: stretch; margin-bottom: .3rem; }
.forest-list .pick {
  flex: 1; text-align: left; display: flex; flex-direction: column; gap: .1rem; min-width: 0;
}
.forest-list .pick span { font-size: .75rem; color: var(--muted); }
.forest-list .pick strong { overflow: hidden; text-overflow: ellipsis; white-space: nowrap; }
.forest-list li.selected .pick { border-color: var(--accent); background: #e7f1e9; }
.forest-list .remove { padding: .2rem .5rem; }

.plan-form { display: grid; grid-template-columns: 1fr 1fr; column-gap: .6rem; }
.plan-form label[for=algorithm], .plan-form #algorithm, .plan-form button { grid-column: 1 / -1; }
.progress { margin-top: .7rem; }
.bar { height: 10px; border-radius: 5px; background: var(--ground); overflow: hidden; }
.bar span { display: block; height: 100%; width: 0; background: var(--accent); transition: width .3s; }
.progress p { margin: .4rem 0; font-size: .85rem; }

.total-line { font-size: 1.1rem; margin: .3rem 0 .6rem; }
.rounds { width: 100%; border-collapse: collapse; font-size: .85rem; }
.rounds th, .rounds td { text-align: left; padding: .25rem .3rem; border-bottom: 1px solid var(--line); }
.rounds td:nth-child(2) { font-variant-numeric: tabular-nums; }
.swatch { display: inline-block; width: .8rem; height: .8rem; border-radius: 2px; vertical-align: -1px; margin-right: .3rem; }
.missions { font-size: .8rem; margin-top: .5rem; }
.missions ul { margin: .2rem 0; padding-left: 1rem; }
.downloads { margin: .3rem 0 0; padding-left: 1rem; font-size: .85rem; columns: 2; }
.downloads li { margin-bottom: .2rem; }
a { color: #1f5fa8; }

.plan-list { list-style: none; margin: .4rem 0 0; padding: 0; font-size: .85rem; max-height: 200px; overflow-y: auto; }
.plan-list button { width: 100%; text-align: left; margin-bottom: .25rem; font-size: .8rem; }

.map-head { display: flex; justify-content: space-between; align-items: center; gap: .5rem; flex-wrap: wrap; }
.tabs { display: flex; gap: .3rem; }
.tabs [aria-selected=true] { background: var(--accent); color: #fff; border-color: var(--accent); }
.edit-tools {
  border: 1px solid var(--line); border-radius: 6px; margin: .6rem 0 0; padding: .3rem .6rem .5rem;
  display: flex; flex-wrap: wrap; gap: .2rem 1rem; align-items: center;
}
.edit-tools legend { font-size: .8rem; color: var(--muted); padding: 0 .2rem; }
.edit-tools label { display: inline-flex; align-items: center; gap: .25rem; margin: 0; color: var(--ink); font-size: .85rem; }
.edit-tools .name-field input { width: 6rem; }
.svg-view { margin-top: .6rem; line-height: 0; }
.svg-view svg { width: 100%; height: auto; max-height: 78vh; display: block; }
.svg-view.editing svg { cursor: crosshair; }
.svg-view.removing .point { cursor: pointer; }
.svg-view.removing .point:hover path, .svg-view.removing .point:hover circle { stroke: var(--danger); stroke-width: 3; }
.hint { margin: .4rem 0 0; min-height: 1.1em; }

.problem {
  margin: .8rem .8rem 0; padding: .6rem 2.2rem .6rem .8rem; border-radius: var(--radius);
  background: #fdecec; border: 1px solid #e5a3a3; color: #5c1010; position: relative;
}
.problem p { margin: .2rem 0; }
.problem ul { margin: .2rem 0 0; padding-left: 1.1rem; font-size: .9rem; }
.problem code { font-size: .85em; background: #fff4f4; padding: 0 .2em; border-radius: 3px; }
.problem .close { position: absolute; top: .3rem; right: .4rem; border: 0; background: none; font-size: 1.2rem; }

@media (max-width: 760px) {
  .layout { grid-template-columns: minmax(0, 1fr); padding: .5rem; gap: .5rem; }
  /* One column in reading order: pick a forest, see it, plan it, read the result. */
  .side, .main { display: contents; }
  .c-forests { order: 1; } .c-create { order: 2; } .map-card { order: 3; } .c-plan { order: 4; }
  .c-result { order: 5; } .chart-card { order: 6; } .c-history { order: 7; } .c-settings { order: 8; }
  .top { padding: .5rem .7rem; }
  .top h1 span { display: none; }
  .svg-view svg { max-height: none; }
  .downloads { columns: 1; }
}
)lookout_static"},
    };
    return kAssets;
}

}  // namespace lookout::server
