// The results: the evaluation request, the ranking table, the warnings, the
// energy breakdown and the plots along the route. Every figure comes from
// the model (`evaluate`, `rank`); this file converts units and draws.

import { el, clear, $, COLORS } from './dom.js';
import { T, UNITS, LOSS_NAMES, MODE_WORDS, num, duration, kwh, economy } from './text.js';
import { state, derived } from './state.js';
import { call } from './engine.js';
import { HYBRID_MODE } from './model.js';
import { showError } from './messages.js';
import { lineChart, stackedBars } from './chart.js';

/** The model's evaluate request for `routes` and `vehicle` (a checked spec) with the page's options. */
export function request(routes = state.routes, vehicle = derived.spec) {
  const req = { vehicle: call('spec_in_form', vehicle, state.model), routes: routes.map((r) => ({ name: r.name, nodes: r.nodes })), weight: state.weight, objective: state.objective, max_series_points: 1500 };
  if (vehicle.powertrain !== 'conventional' && state.soc !== null) req.soc_initial_pct = state.soc;
  if (vehicle.powertrain === 'phev') req.charge_balance = state.chargeBalance;
  return req;
}

/** Evaluates the comparison into `derived` (nothing without routes; the model's message on failure). */
export function evaluate() {
  derived.result = null; derived.ranking = null;
  if (!state.routes.length) return;
  try {
    derived.result = call('evaluate', request());
    derived.ranking = derived.result.ranking;
  } catch (e) {
    showError(e.message);
    derived.result = null; derived.ranking = null;
  }
}

/** Ranks the last result again for the page's weight and objective; false if there was none or it failed. */
export function rerank() {
  const { result } = derived;
  if (!result) return false;
  try {
    derived.ranking = call('rank', result.results.map((r) => r.summary), state.weight, state.objective);
  } catch (e) { showError(e.message); return false; }
  renderRanking();
  return true;
}

const dash = '–';
/**
 * The ranking table's figure columns, after Rank and Route (headings in text.js
 * `T.rankingHead`, same order): `k` the cell's data-k, `objective` the model's
 * objective (crates/model/src/rank.rs `Objective`) the column shows, `cell(s, u)` its text for summary `s`.
 */
const COLUMNS = [
  { k: 'time', cell: (s) => duration(s.time_s) },
  { k: 'distance', cell: (s, u) => num(s.distance_m * u.dist.f, 2) },
  { k: 'energy', objective: 'energy', cell: (s) => num(kwh(s.energy_kj), 3) },
  { k: 'fuel', cell: (s, u) => (s.powertrain === 'bev' ? dash : num(s[u.fuel.key], 3)) },
  { k: 'grid', cell: (s) => (s.powertrain === 'conventional' ? dash : num(kwh(s.grid_kj), 3)) },
  { k: 'soccorr', cell: (s) => (s.powertrain === 'phev' ? num(kwh(s.soc_corrected_fuel_kj), 3) : dash) },
  { k: 'economy', cell: (s) => economy(s, state.units) },
  { k: 'wh', cell: (s) => num(state.units === 'us' ? s.wh_per_mi : s.wh_per_km, 1) },
  { k: 'ghg', objective: 'ghg', cell: (s) => num(s.ghg_g, 0) },
  { k: 'peu', objective: 'peu', cell: (s) => num(s.peu_kwh, 3) },
];
/** The columns before COLUMNS (Rank, Route). */
const LEAD = 2;

/** The answer at first sight, above the page: the best route against the runner-up, for this car. */
export function renderAnswer() {
  const p = $('#answer');
  const v = derived.ranking && state.view !== 'diagnose' ? call('versus', derived.ranking) : null;
  p.textContent = v ? T.answer(derived.spec?.name || derived.result?.vehicle || '', v) : '';
  p.hidden = !v;
}

export function renderRanking() {
  const { result, ranking } = derived;
  const u = UNITS[state.units];
  const head = clear($('#ranking-head'));
  const body = clear($('#ranking'));
  renderAnswer();
  if (!ranking) return;
  const obj = state.objective;
  const at = COLUMNS.findIndex((c) => c.objective === obj);
  const hi = at < 0 ? -1 : LEAD + at;
  head.append(el('tr', {}, T.rankingHead(u).map((c, i) => el('th', { scope: 'col', class: i === hi ? 'objective' : null, text: c }))));
  for (const r of ranking) {
    const s = result.results[r.index].summary;
    const tr = el('tr', { dataset: { route: r.route, rank: String(r.rank) }, class: r.rank === 1 ? 'best' : null },
      el('td', { class: 'rank', text: T.rank(r.rank) }),
      el('th', { scope: 'row', class: 'name' }, el('span', { class: 'swatch-dot', 'aria-hidden': 'true', dataset: { c: String(r.index % COLORS.length) } }), el('span', { text: r.route })),
      COLUMNS.map((c) => el('td', { dataset: { k: c.k }, class: c.objective && c.objective === obj ? 'objective' : null, text: c.cell(s, u) })),
      el('td', { dataset: { k: 'score' }, text: num(r.score, 4) }));
    body.append(tr);
  }
  $('#weight-value').textContent = T.weightValue(state.weight);
}

/** The bars' colours by balance row. */
export const LOSS_COLORS = {
  road_load: '#74c0fc', grade: '#a9e34b', friction_brake_loss: '#ff8787', driveline_loss: '#ffa94d',
  transmission_loss: '#ffd43b', motor_loss: '#b197fc', accessory_load: '#63e6be', battery_loss: '#e599f7',
  charging_loss: '#faa2c1', engine_idle_loss: '#868e96', engine_decel_loss: '#adb5bd', engine_loss: '#495057',
  engine_start_loss: '#212529',
};

/** The breakdown's bars (kWh) for the model's `results`, labelled `names`. */
export function breakdownBars(results, names) {
  return results.map((res, i) => {
    const byRow = Object.fromEntries(res.balance.map((b) => [b.row, b.net_kj]));
    return { label: names[i], segments: LOSS_NAMES.filter(([k]) => k in byRow).map(([k, name]) => ({ key: k, name, value: kwh(byRow[k]) })) };
  });
}

export function renderResults() {
  renderRanking();
  const { result, spec } = derived;
  const u = UNITS[state.units];
  const warn = clear($('#warnings'));
  const bd = clear($('#breakdown'));
  const plots = clear($('#plots'));
  if (!result) {
    if (!state.routes.length) bd.append(el('p', { class: 'muted', text: T.addRoutes }));
    return;
  }
  const names = state.routes.map((r) => r.name);
  // warnings
  result.results.forEach((res, i) => {
    if (res.summary.unbalanced) warn.append(el('p', { class: 'warning', dataset: { k: 'charge-balance' } }, el('strong', { text: names[i] }), T.noteEnd(T.unbalanced(res.summary))));
    for (const w of res.warnings) {
      warn.append(el('p', { class: 'warning' }, el('strong', { text: names[i] }), T.warning(w, u)));
    }
  });
  // breakdown
  bd.append(stackedBars({ title: T.breakdownTitle, unit: T.kwhUnit, digits: 2, colors: LOSS_COLORS, bars: breakdownBars(result.results, names) }));
  // plots
  const lines = (key, f = (v) => v) => result.results.map((res, i) => ({ name: names[i], color: COLORS[i % COLORS.length], x: res.series.distance_m.map((d) => d * u.dist.f), y: Array.from(res.series[key], f) }));
  const xLabel = T.xDistance(u);
  plots.append(lineChart({ title: T.speedPlot(u), xLabel, yLabel: u.speed.name, lines: lines('speed_mps', (v) => v * u.speed.f), zero: true }));
  plots.append(lineChart({ title: T.elevationPlot(u), xLabel, yLabel: u.distShort.name, lines: lines('elevation_m', (v) => v * u.distShort.f) }));
  plots.append(lineChart({ title: T.tractivePlot, xLabel, yLabel: T.kw, lines: lines('tractive_kw'), zero: true }));
  if (spec.powertrain !== 'conventional') plots.append(lineChart({ title: T.socPlot, xLabel, yLabel: T.percent, lines: lines('soc_pct') }));
  if (spec.transmission) {
    const n = spec.transmission.gear_ratios.length;
    plots.append(lineChart({ title: T.gearPlot, xLabel, yLabel: T.gear, lines: lines('gear').map((l) => ({ ...l, step: true })), yTicks: Array.from({ length: n + 1 }, (_, g) => ({ value: g, label: String(g) })) }));
  }
  if (spec.powertrain === 'phev') {
    plots.append(lineChart({ title: T.modePlot, xLabel, yLabel: T.mode, lines: lines('mode').map((l) => ({ ...l, step: true })),
      yTicks: Object.entries(HYBRID_MODE).map(([name, value]) => ({ value, label: MODE_WORDS.tick[name] })) }));
  }
}
