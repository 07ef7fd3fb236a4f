// The results: the evaluation request, the ranking table, the warnings, the
// energy breakdown and the plots along the route. Every figure comes from
// the model (`evaluate`, `rank`); this file converts units and draws.

import { el, clear, $, COLORS } from './dom.js';
import { T, UNITS, LOSS_NAMES, MODE_WORDS, PRICES, GAL_L, num, duration, kwh, economy, vehicleName } from './text.js';
import { state, derived } from './state.js';
import { call } from './engine.js';
import { HYBRID_MODE } from './model.js';
import { showError } from './messages.js';
import { lineChart, stackedBars, fitted } from './chart.js';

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
/** The cost of summary `s` at `price` ({kwh, l}: per kWh from the grid, per litre of fuel): a price times the model's amounts. */
const cost = (s, price) => (s.powertrain === 'bev' ? 0 : s.fuel_l * price.l) + (s.powertrain === 'conventional' ? 0 : kwh(s.grid_kj) * price.kwh);
/**
 * The ranking table's figure columns, after Rank and Route (headings in text.js
 * `T.col`): `k` the cell's data-k, `objective` the model's objective
 * (crates/model/src/rank.rs `Objective`) the column shows, `more` a column
 * shown only with “More columns”, `when(spec)` whether the vehicle has it,
 * `cell(s, u)` its text for summary `s`.
 */
const COLUMNS = [
  { k: 'energy', objective: 'energy', cell: (s) => num(kwh(s.energy_kj), 2) },
  { k: 'time', cell: (s) => duration(s.time_s) },
  { k: 'distance', cell: (s, u) => num(s.distance_m * u.dist.f, 1) },
  { k: 'ghg', objective: 'ghg', cell: (s) => num(s.ghg_g / 1000, 2), title: (s) => T.co2Everyday(s.ghg_g) },
  // A battery that ran below empty arrives empty (the model's SOC below 0 % is no charge the car has).
  { k: 'soc', when: (spec) => spec.powertrain !== 'conventional', cell: (s) => (s.not_drivable?.why === 'battery_empty' ? T.socEmpty : T.socArrive(s.soc_final_pct)) },
  { k: 'cost', cell: (s) => T.money(cost(s, price()), state.units) },
  { k: 'economy', more: true, cell: (s) => economy(s, state.units) },
  // In metric the economy column is already energy per 100 km.
  { k: 'wh', more: true, when: () => state.units === 'us', cell: (s) => num(s.wh_per_mi, 0) },
  { k: 'fuel', more: true, when: (spec) => spec.powertrain !== 'bev', cell: (s, u) => (s.powertrain === 'bev' ? dash : num(s[u.fuel.key], 3)) },
  { k: 'grid', more: true, when: (spec) => spec.powertrain !== 'conventional', cell: (s) => (s.powertrain === 'conventional' ? dash : num(kwh(s.grid_kj), 3)) },
  { k: 'soccorr', more: true, when: (spec) => spec.powertrain === 'phev', cell: (s) => (s.powertrain === 'phev' ? num(kwh(s.soc_corrected_fuel_kj), 3) : dash) },
  { k: 'peu', objective: 'peu', more: true, cell: (s) => num(s.peu_kwh, 3) },
];

/** The prices the cost column uses: the user's, or the defaults of the units (text.js `PRICES`). */
export function price() {
  return state.price || PRICES[state.units];
}

/** The answer at first sight, above the page: the best route against the runner-up, for this car. */
export function renderAnswer() {
  const p = $('#answer');
  const show = derived.ranking && state.view !== 'diagnose';
  const v = show ? call('versus', derived.ranking) : null;
  const vehicle = (derived.spec && vehicleName(derived.spec)) || derived.result?.vehicle || '';
  let text = v ? T.answer(vehicle, v) : '';
  if (!v && show) {
    // Fewer than two drivable routes: say which one the car can drive, or that it can drive none.
    const drivable = derived.ranking.filter((r) => r.rank !== null);
    if (derived.ranking.length > drivable.length) text = drivable.length ? T.onlyDrivable(vehicle, drivable[0].route) : T.noneDrivable(vehicle);
  }
  p.textContent = text;
  p.hidden = !text;
}

/** Whether the ranking shows every column (“More columns”). */
let more = false;

export function renderRanking() {
  const { result, ranking, spec } = derived;
  const u = UNITS[state.units];
  const head = clear($('#ranking-head'));
  const body = clear($('#ranking'));
  const notes = clear($('#ranking-notes'));
  renderAnswer();
  const toggle = $('#more-columns');
  toggle.hidden = !ranking;
  if (!ranking) return;
  const cols = COLUMNS.filter((c) => !c.when || !spec || c.when(spec));
  const obj = state.objective;
  const table = $('#ranking-table');
  table.classList.toggle('all-columns', more);
  toggle.textContent = more ? T.fewerColumns : T.moreColumns;
  toggle.setAttribute('aria-expanded', String(more));
  const cls = (c) => [c.more ? 'more' : null, c.objective && c.objective === obj ? 'objective' : null].filter(Boolean).join(' ') || null;
  const th = (k, text, c = {}) => el('th', { scope: 'col', class: cls(c), dataset: { k }, title: T.colTitle[k] || null, text });
  head.append(el('tr', {},
    th('rank', T.col.rank), th('route', T.col.route),
    cols.map((c) => th(c.k, T.col[c.k](u, state.units), c)),
    th('score', T.col.score, { more: true })));
  const first = ranking[0];
  for (const r of ranking) {
    const s = result.results[r.index].summary;
    const nd = s.not_drivable;
    const line = nd ? T.notDrivable(nd, u) : r === first ? T.theBest : T.vsBest(r);
    const tr = el('tr', { dataset: { route: r.route, rank: String(r.rank ?? '') }, class: nd ? 'not-drivable' : r.rank === 1 ? 'best' : null },
      el('td', { class: 'rank', text: T.rank(r.rank) }),
      el('th', { scope: 'row', class: 'name', dataset: { rank: T.rank(r.rank) } },
        el('span', { class: 'swatch-dot', 'aria-hidden': 'true', dataset: { c: String(r.index % COLORS.length) } }), el('span', { text: r.route }),
        el('span', { class: 'vs-best', dataset: { k: nd ? 'not-drivable' : 'vs-best' }, text: line })),
      cols.map((c) => el('td', { dataset: { k: c.k }, class: cls(c), title: c.title ? c.title(s) : null, text: c.cell(s, u) })),
      el('td', { dataset: { k: 'score' }, class: 'more', text: num(r.score, 3) }));
    body.append(tr);
  }
  // Notes by the ranking: routes of very different lengths, and the best route's CO₂ in everyday terms.
  const ds = result.results.map((x) => x.summary.distance_m);
  const [lo, hi] = [Math.min(...ds), Math.max(...ds)];
  if (ranking.length > 1 && lo > 0 && hi / lo > LENGTH_RATIO) notes.append(el('p', { class: 'note', dataset: { k: 'lengths' }, text: T.differentLengths(lo, hi, u) }));
  if (more) notes.append(el('p', { class: 'muted small-text', dataset: { k: 'score' }, text: T.scoreNote }));
  const best = ranking.find((r) => r.rank !== null);
  if (best) notes.append(el('p', { class: 'muted small-text', dataset: { k: 'co2' }, text: T.co2Note(best.route, result.results[best.index].summary.ghg_g) }));
  $('#weight-value').textContent = T.weightValue(state.weight);
}

/**
 * The routes compared may be different trips when the longest is more than this many times the
 * shortest (a detour by the motorway can be two thirds longer than the way through town: the
 * bundled demo's are 7.4 and 12.3 km, one trip).
 */
const LENGTH_RATIO = 2;

/** Wires the “More columns” toggle and the price inputs. */
export function wireResults(changed) {
  $('#more-columns').addEventListener('click', () => { more = !more; renderRanking(); });
  const kwhIn = $('#price-kwh'), fuelIn = $('#price-fuel');
  const read = () => {
    const a = Number(kwhIn.value), b = Number(fuelIn.value);
    if (!(a >= 0 && b >= 0) || kwhIn.value === '' || fuelIn.value === '') return;
    // The fuel price is entered per litre or per gallon (the units) and kept per litre.
    state.price = { kwh: a, l: state.units === 'us' ? b / GAL_L : b };
    renderRanking();
    changed();
  };
  kwhIn.addEventListener('change', read);
  fuelIn.addEventListener('change', read);
}

/** Shows the prices in the page's units. */
export function renderPrices() {
  const p = price();
  $('#price-kwh').value = String(+p.kwh.toFixed(3));
  $('#price-fuel').value = String(+(state.units === 'us' ? p.l * GAL_L : p.l).toFixed(3));
  $('#price-kwh-label').textContent = T.priceKwh(state.units);
  $('#price-fuel-label').textContent = T.priceFuel(state.units);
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

/** `a` (a series channel) times `f`, as a new array (a plain loop: Array.from with a map function is about 15× slower). */
function scaled(a, f) {
  const out = new Float64Array(a.length);
  for (let i = 0; i < a.length; i++) out[i] = a[i] * f;
  return out;
}

/** Which drawing of the charts is the latest asked for (a deferred one that is not is dropped). */
let chartsAsked = 0;

/**
 * Shows the last result: the ranking, the answer and the warnings at once;
 * the breakdown and the plots, below them and most of a redraw's time, at
 * once too, or with `later` once the frame that shows the ranking has been
 * painted (the charts shown until then stay, and are replaced whole).
 */
export function renderResults({ later = false } = {}) {
  renderRanking();
  const { result } = derived;
  const u = UNITS[state.units];
  const warn = clear($('#warnings'));
  const ask = ++chartsAsked;
  if (!result) {
    const bd = clear($('#breakdown'));
    clear($('#plots'));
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
  if (later) requestAnimationFrame(() => setTimeout(() => { if (ask === chartsAsked && derived.result) renderCharts(); }, 0));
  else renderCharts();
}

/** The breakdown and the plots of the last result. */
function renderCharts() {
  const { result, spec } = derived;
  const u = UNITS[state.units];
  const bd = clear($('#breakdown'));
  const plots = clear($('#plots'));
  const names = state.routes.map((r) => r.name);
  // breakdown and plots, measured together (chart.js `fitted`)
  const charts = [[bd, (width) => stackedBars({ title: T.breakdownTitle, unit: T.kwhUnit, digits: 2, colors: LOSS_COLORS, bars: breakdownBars(result.results, names), width })]];
  const plot = (make) => charts.push([plots, make]);
  // The distance axis once per route, shared by every plot.
  const xs = result.results.map((res) => scaled(res.series.distance_m, u.dist.f));
  const lines = (key, f = 1) => result.results.map((res, i) => ({ name: names[i], color: COLORS[i % COLORS.length], x: xs[i], y: scaled(res.series[key], f) }));
  const xLabel = T.xDistance(u);
  plot((width) => lineChart({ title: T.speedPlot(u), xLabel, yLabel: u.speed.name, lines: lines('speed_mps', u.speed.f), zero: true, width }));
  plot((width) => lineChart({ title: T.elevationPlot(u), xLabel, yLabel: u.distShort.name, lines: lines('elevation_m', u.distShort.f), width }));
  plot((width) => lineChart({ title: T.tractivePlot, xLabel, yLabel: T.kw, lines: lines('tractive_kw'), zero: true, width }));
  if (spec.powertrain !== 'conventional') plot((width) => lineChart({ title: T.socPlot, xLabel, yLabel: T.percent, lines: lines('soc_pct'), width }));
  if (spec.transmission) {
    const n = spec.transmission.gear_ratios.length;
    plot((width) => lineChart({ title: T.gearPlot, xLabel, yLabel: T.gear, lines: lines('gear').map((l) => ({ ...l, step: true })), yTicks: Array.from({ length: n + 1 }, (_, g) => ({ value: g, label: String(g) })), width }));
  }
  if (spec.powertrain === 'phev') {
    plot((width) => lineChart({ title: T.modePlot, xLabel, yLabel: T.mode, lines: lines('mode').map((l) => ({ ...l, step: true })),
      yTicks: Object.entries(HYBRID_MODE).map(([name, value]) => ({ value, label: MODE_WORDS.tick[name] })), width }));
  }
  fitted(charts);
}
