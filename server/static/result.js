// Lookout dashboard: a finished plan's result card: the total, the rounds, the UAVs and
// their timelines (fleet plans), mission files per sortie and the downloads.
import { $, el } from './api.js';
import { isFleetPlan, stopsOf, renderFleetResult } from './flights.js';

const ROUND_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

function fileStem(forest) {
  const name = (forest && forest.name) || 'forest';
  const stem = name.replace(/[^A-Za-z0-9._-]/g, '-');
  return /^\.*$/.test(stem) ? 'forest' : stem;
}

export function renderResult(plan, forest) {
  const result = plan.result;
  const total = $('total-km');
  total.textContent = `${result.total_km.toFixed(2)} km`;
  total.setAttribute('data-km', String(result.total_km));
  const notes = [];
  if (result.flight_minutes !== undefined) notes.push(`${Math.round(result.flight_minutes)} min flying`);
  if (plan.partial) notes.push('best so far: the run was stopped');
  if (result.proven_optimal) notes.push('proven optimal');
  else if (typeof result.lower_bound_km === 'number') {
    notes.push(`at most ${result.gap_pct.toFixed(2)} % above the best possible (bound ${result.lower_bound_km.toFixed(2)} km)`);
  }
  notes.push(`plan ${plan.id}, ${plan.algorithm}, seed ${plan.seed}`);
  $('result-note').textContent = `(${notes.join('; ')})`;
  const link = new URL(`#/plans/${plan.id}`, window.location.href).href;
  $('plan-link').href = link;
  $('plan-link').textContent = link;

  const body = $('rounds-body');
  body.replaceChildren();
  // A fleet plan's colours are its UAVs' (see the UAV table); a plain plan's, its rounds'.
  const fleet = isFleetPlan(plan);
  result.rounds.forEach((round, r) => {
    const swatch = el('span', { class: 'swatch' });
    swatch.style.background = ROUND_COLOURS[r % ROUND_COLOURS.length];
    body.append(el('tr', {},
      el('td', {}, fleet ? '' : swatch, String(r + 1)),
      el('td', { text: round.distance_km.toFixed(2) }),
      el('td', { text: `${round.sorties.length} × (${round.sorties.map((s) => stopsOf(s).length).join(' + ')} stops)` })));
  });
  renderFleetResult($('fleet-result'), plan, forest);
  renderMissions(plan, forest);

  const stem = `${fileStem(forest)}-plan${plan.id}`;
  const downloads = [
    ['GeoJSON (sorties and stops)', `/v1/plans/${plan.id}/geojson`, `${stem}.geojson`],
    ['Route picture (SVG)', `/v1/plans/${plan.id}/route.svg`, `${stem}-route.svg`],
    ['Convergence chart (SVG)', `/v1/plans/${plan.id}/convergence.svg`, `${stem}-convergence.svg`],
    ['Plan document (JSON)', `/v1/plans/${plan.id}`, `${stem}.json`],
  ];
  if (forest && forest.crs === 'wgs84') downloads.push(['Google Earth (KML)', `/v1/plans/${plan.id}/route.kml`, `${stem}.kml`]);
  $('downloads').replaceChildren(...downloads.map(([text, href, download]) =>
    el('li', {}, el('a', { href, download, text }))));
  $('result-card').dataset.planId = String(plan.id);
  $('result-card').hidden = false;
}

function renderMissions(plan, forest) {
  const missions = $('missions');
  missions.replaceChildren();
  if (!forest || forest.crs !== 'wgs84') {
    missions.append(el('p', { class: 'muted',
      text: 'Mission files and KML need a wgs84 forest (lon/lat); this one is planar (km).' }));
    return;
  }
  const altitude = el('input', { id: 'alt-m', type: 'number', min: '1', max: '1000', step: 'any', value: '60' });
  missions.append(el('h3', { text: 'Mission files (QGroundControl)' }),
    el('label', { for: 'alt-m', text: 'Altitude above home (m)' }), altitude);
  const list = el('ul');
  const links = [];
  plan.result.rounds.forEach((round, r) => {
    round.sorties.forEach((sortie, s) => {
      const base = `/v1/plans/${plan.id}/sorties/${r + 1}/${s + 1}`;
      const name = `${fileStem(forest)}-r${r + 1}-s${s + 1}`;
      const planLink = el('a', { href: `${base}/mission.plan`, download: `${name}.plan`, text: '.plan' });
      const wplLink = el('a', { href: `${base}/mission.waypoints`, download: `${name}.waypoints`, text: '.waypoints' });
      links.push([planLink, `${base}/mission.plan`], [wplLink, `${base}/mission.waypoints`]);
      const who = Array.isArray(sortie) ? '' : ` by ${sortie.base} UAV ${sortie.uav}`;
      list.append(el('li', {}, `Round ${r + 1}, sortie ${s + 1}${who} (${stopsOf(sortie).length} stops): `,
        planLink, ' ', wplLink));
    });
  });
  altitude.addEventListener('input', () => {
    const alt = encodeURIComponent(altitude.value);
    for (const [link, path] of links) link.href = `${path}?alt_m=${alt}`;
  });
  missions.append(list);
}
