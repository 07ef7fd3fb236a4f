// Event mode (#event, #event.<link>): the comparison as full-screen slides,
// for a stand or a talk. The default shows the three bundled Camaros on the
// default routes. Every figure comes from the model's `evaluate`.

import { el, clear, $ } from './dom.js';
import { T, UNITS, economy } from './text.js';
import { state, DEFAULT, EVENT_PRESETS } from './state.js';
import { call } from './engine.js';
import { decode } from './share.js';
import { stackedBars } from './chart.js';
import { specFor } from './vehicle-form.js';
import { buildRoute } from './routes-panel.js';
import { breakdownBars, LOSS_COLORS } from './results.js';
import { build } from './link.js';

let slides = [];
let slideAt = 0;

/** Shows event mode for the link fragment `frag` (without one: the default routes for the three Camaros). */
export async function enterEvent(frag) {
  $('#main').hidden = true;
  $('#event').hidden = false;
  document.body.classList.add('event-on');
  const box = clear($('#event-slide'));
  box.append(el('p', { class: 'event-big', text: T.loading }));
  try {
    let cases;
    if (frag) {
      const comp = await decode(frag);
      const b = await build(comp);
      cases = [{ ...b, comp }];
    } else {
      const comp = { ...DEFAULT, routes: DEFAULT.routes };
      const routes = [];
      for (const r of comp.routes) routes.push(await buildRoute(r));
      cases = EVENT_PRESETS.map((id) => ({ vehicle: specFor({ preset: id, overrides: {} }), routes, comp: { ...comp, weight: 1 } }));
    }
    slides = makeSlides(cases);
  } catch (e) {
    slides = [() => el('div', {}, el('h2', { text: T.notShown }), el('p', { class: 'event-big', text: e.message }))];
  }
  slideAt = 0;
  showSlide();
  $('#event-slide').focus();
}

export function exitEvent() {
  $('#event').hidden = true;
  $('#main').hidden = false;
  document.body.classList.remove('event-on');
  if (location.hash.startsWith('#event')) history.replaceState(null, '', location.pathname + location.search);
}

export const inEvent = () => !$('#event').hidden;

function makeSlides(cases) {
  const u = UNITS[state.units];
  const out = [];
  const routeNames = cases[0].routes.map((r) => r.name);
  out.push(() => el('div', { class: 'event-title' },
    el('h2', { text: T.eventTitle }),
    el('p', { class: 'event-big', text: T.eventSubtitle(routeNames, cases) }),
    el('p', { class: 'muted', text: T.eventHelp })));
  const rows = [];
  for (const c of cases) {
    const req = { vehicle: call('spec_in_form', c.vehicle, c.comp.model), routes: c.routes.map((r) => ({ name: r.name, nodes: r.nodes })), weight: c.comp.weight, objective: c.comp.objective, max_series_points: 400 };
    if (c.comp.soc !== null && c.vehicle.powertrain !== 'conventional') req.soc_initial_pct = c.comp.soc;
    if (c.vehicle.powertrain === 'phev') req.charge_balance = c.comp.chargeBalance;
    const res = call('evaluate', req);
    rows.push({ c, res });
    const best = res.ranking[0], other = res.ranking[1];
    out.push(() => {
      const cards = res.ranking.map((r) => {
        const s = res.results[r.index].summary;
        return el('div', { class: r.rank === 1 ? 'event-card best' : 'event-card' },
          el('div', { class: 'event-rank', text: T.rank(r.rank) }),
          el('div', { class: 'event-route', text: r.route }),
          el('div', { class: 'event-num', text: T.eventEnergy(s) }),
          el('div', { text: T.eventTime(s, u) }),
          el('div', { text: economy(s, state.units) }),
          el('div', { text: T.eventGhg(s) }));
      });
      let verdict = '';
      if (other) {
        const v = call('versus', res.ranking);
        verdict = T.eventVerdict(best.route, other.route, v.energy_saved_pct, v.time_longer_s / 60);
      }
      return el('div', {}, el('h2', { text: c.vehicle.name }), el('div', { class: 'event-cards' }, cards), el('p', { class: 'event-verdict', text: verdict }));
    });
    out.push(() => el('div', {}, el('h2', { text: T.eventBreakdown(c.vehicle.name) }),
      stackedBars({ title: T.eventBarsTitle, unit: T.kwhUnit, digits: 2, colors: LOSS_COLORS, bars: breakdownBars(res.results, c.routes.map((r) => r.name)) })));
  }
  if (cases.length > 1) {
    out.push(() => el('div', {}, el('h2', { text: T.eventSummary }),
      el('table', { class: 'event-table' },
        el('thead', {}, el('tr', {}, el('th', { text: T.eventVehicle }), routeNames.map((n) => el('th', { text: n })), el('th', { text: T.eventGreener }))),
        el('tbody', {}, rows.map(({ c, res }) => el('tr', {}, el('th', { text: c.vehicle.name }),
          res.results.map((x) => el('td', { text: T.eventKwh(x.summary.energy_kj) })),
          el('td', { text: res.ranking[0].route })))))));
  }
  return out;
}

function showSlide() {
  const box = clear($('#event-slide'));
  box.append(slides[slideAt]());
  $('#event-pos').textContent = T.slidePos(slideAt, slides.length);
  $('#event-prev').disabled = slideAt === 0;
  $('#event-next').disabled = slideAt === slides.length - 1;
}
function moveSlide(d) { const n = Math.min(slides.length - 1, Math.max(0, slideAt + d)); if (n !== slideAt) { slideAt = n; showSlide(); } }

/** The slides' buttons and keys. */
export function wireEvent() {
  $('#event-prev').addEventListener('click', () => moveSlide(-1));
  $('#event-next').addEventListener('click', () => moveSlide(1));
  $('#event-exit').addEventListener('click', exitEvent);
  document.addEventListener('keydown', (e) => {
    if ($('#event').hidden) return;
    if (['ArrowRight', 'PageDown', ' '].includes(e.key)) { e.preventDefault(); moveSlide(1); }
    else if (['ArrowLeft', 'PageUp'].includes(e.key)) { e.preventDefault(); moveSlide(-1); }
    else if (e.key === 'Escape') exitEvent();
  });
}
