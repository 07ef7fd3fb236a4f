// Event mode (#event, #event.<link>): the comparison as full-screen slides,
// for a stand or a talk. It presents the page's own comparison (the routes,
// the car and the slider as they are; "Present this comparison") or a link's,
// and the same routes for a few other cars, to show that the car changes the
// answer. A kiosk loop moves on by itself, pauses on any touch, click or key
// and resumes after a while without input. Every figure comes from the
// model's `evaluate`; this file only lays the slides out.
//
// For tests and booths, the loop's timing can be set in the address:
// `?event-interval=MS` (time per slide, default 12 s) and `?event-resume=MS`
// (quiet time after an input before it resumes, default 45 s), or as
// data-interval / data-resume on #event.

import { el, clear, $ } from './dom.js';
import { T, UNITS, economy, vehicleName, vehicleType } from './text.js';
import { state, derived, DEFAULT, EVENT_PRESETS } from './state.js';
import { call } from './engine.js';
import { decode } from './share.js';
import { specFor } from './vehicle-form.js';
import { breakdownBars, LOSS_COLORS } from './results.js';
import { build } from './link.js';

const INTERVAL_MS = 12000;
const RESUME_MS = 45000;

let slides = [];
let slideAt = 0;
const loop = { timer: null, resumeTimer: null, interval: INTERVAL_MS, resume: RESUME_MS, mode: 'playing' };

/** The loop's timing: the address' parameters, else #event's data attributes, else the defaults. */
function timing() {
  const q = new URLSearchParams(location.search);
  const box = $('#event');
  const ms = (v) => (Number(v) > 0 ? Number(v) : null);
  loop.interval = ms(q.get('event-interval')) || ms(box.dataset.interval) || INTERVAL_MS;
  loop.resume = ms(q.get('event-resume')) || ms(box.dataset.resume) || RESUME_MS;
}

/**
 * Shows event mode: for the link fragment `frag` its comparison; without one the page's own
 * (the default comparison if it has no routes). Either way also for EVENT_PRESETS' cars.
 */
export async function enterEvent(frag) {
  $('#main').hidden = true;
  $('#event').hidden = false;
  document.body.classList.add('event-on');
  stopLoop();
  const box = clear($('#event-slide'));
  box.append(el('p', { class: 'event-big', text: T.loading }));
  try {
    let own;
    if (frag) {
      const comp = await decode(frag);
      own = { ...(await build(comp)), comp };
    } else if (state.routes.length && derived.spec) {
      own = { vehicle: derived.spec, routes: state.routes, comp: { vehicle: state.vehicle, weight: state.weight, objective: state.objective, soc: state.soc, chargeBalance: state.chargeBalance, model: state.model } };
    } else {
      const comp = structuredClone(DEFAULT);
      own = { ...(await build(comp)), comp };
    }
    // The other cars, as presets (the own car's preset without changes is not repeated).
    const v = own.comp.vehicle;
    const ownPreset = v && v.preset && !Object.keys(v.overrides || {}).length ? v.preset : null;
    const others = EVENT_PRESETS.filter((id) => id !== ownPreset)
      .map((id) => ({ vehicle: specFor({ preset: id, overrides: {} }), routes: own.routes, comp: { ...own.comp, vehicle: { preset: id, overrides: {} }, soc: null, chargeBalance: false } }));
    slides = makeSlides([own, ...others]);
  } catch (e) {
    slides = [() => el('div', { class: 'event-page', dataset: { slide: 'error' } }, el('h2', { text: T.notShown }), el('p', { class: 'event-big', text: e.message }))];
  }
  slideAt = 0;
  timing();
  showSlide();
  $('#event-slide').focus();
  setLoop('playing');
}

export function exitEvent() {
  stopLoop();
  $('#event').hidden = true;
  $('#main').hidden = false;
  document.body.classList.remove('event-on');
  if (document.fullscreenElement && document.exitFullscreen) document.exitFullscreen().catch(() => {});
  if (location.hash.startsWith('#event')) history.replaceState(null, '', location.pathname + location.search);
}

export const inEvent = () => !$('#event').hidden;

// ---------------------------------------------------------------- the slides

function evaluateCase(c) {
  const req = { vehicle: call('spec_in_form', c.vehicle, c.comp.model), routes: c.routes.map((r) => ({ name: r.name, nodes: r.nodes })), weight: c.comp.weight, objective: c.comp.objective, max_series_points: 2 };
  if (c.comp.soc !== null && c.comp.soc !== undefined && c.vehicle.powertrain !== 'conventional') req.soc_initial_pct = c.comp.soc;
  if (c.vehicle.powertrain === 'phev') req.charge_balance = !!c.comp.chargeBalance;
  return call('evaluate', req);
}

/** The car's friendly name, with what the model runs (the preset's own name) one click away. */
function carHeading(text, vehicle) {
  const type = vehicleType(vehicle);
  return el('div', { class: 'event-head' },
    el('h2', { text }),
    el('details', { class: 'event-about' },
      el('summary', { text: T.eventAbout }),
      el('p', { text: T.eventAboutText(vehicle.name, type, vehicle.powertrain) })));
}

function cardsSlide(c, res, u) {
  const name = vehicleName(c.vehicle);
  const cards = res.ranking.map((r) => {
    const s = res.results[r.index].summary;
    return el('div', { class: r.rank === 1 ? 'event-card best' : 'event-card', dataset: { route: r.route, rank: String(r.rank) } },
      el('div', { class: 'event-rank', text: r.rank === 1 ? T.eventBest : T.rank(r.rank) }),
      el('div', { class: 'event-route', text: r.route }),
      el('div', { class: 'event-num', 'aria-label': T.eventEnergy(s) }, T.eventEnergyNum(s), el('span', { class: 'event-unit', text: T.eventEnergyUnit })),
      el('div', { class: 'event-fact', text: T.eventTime(s, u) }),
      el('div', { class: 'event-fact', text: economy(s, state.units) }),
      el('div', { class: 'event-fact', text: T.eventGhg(s) }));
  });
  let verdict = '';
  if (res.ranking.length > 1) {
    const v = call('versus', res.ranking);
    verdict = T.eventVerdict(v.best, v.other, v.energy_saved_pct, v.time_longer_s / 60);
  }
  return el('div', { class: 'event-page', dataset: { slide: 'routes', vehicle: name } },
    carHeading(T.eventCarTitle(name), c.vehicle),
    el('div', { class: 'event-cards' }, cards),
    el('p', { class: 'event-verdict', text: verdict }));
}

/** The breakdown as bars the slide's CSS scales to the screen (the page's SVG bars stay small). */
function eventBars(bars) {
  const max = Math.max(1e-9, ...bars.map((b) => b.segments.reduce((s, g) => s + Math.max(0, g.value), 0)));
  const rows = bars.map((b) => {
    const track = el('div', { class: 'ebar-track' });
    let total = 0;
    for (const g of b.segments) {
      if (!(g.value > 0)) continue;
      const seg = el('span', { class: 'ebar-seg', title: T.eventSegment(g.name, g.value) });
      seg.style.width = `${(g.value / max) * 82}%`; // the longest bar leaves room for its total
      seg.style.background = LOSS_COLORS[g.key] || '#888';
      track.append(seg);
      total += g.value;
    }
    track.append(el('span', { class: 'ebar-total', text: T.eventKwhUnit(total) }));
    return el('div', { class: 'ebar-row' }, el('div', { class: 'ebar-label', text: b.label }), track);
  });
  const used = new Map();
  for (const b of bars) for (const g of b.segments) if (g.value > 0) used.set(g.key, g.name);
  const legend = el('ul', { class: 'event-legend' }, [...used].map(([k, n]) => {
    const sw = el('span', { class: 'event-swatch', 'aria-hidden': 'true' });
    sw.style.background = LOSS_COLORS[k] || '#888';
    return el('li', {}, sw, n);
  }));
  return el('figure', { class: 'event-figure' },
    el('figcaption', { text: T.eventBarsTitle }),
    el('div', { class: 'ebars', role: 'img', 'aria-label': T.eventBarsTitle }, rows),
    legend);
}

function breakdownSlide(c, res) {
  const name = vehicleName(c.vehicle);
  return el('div', { class: 'event-page', dataset: { slide: 'breakdown', vehicle: name } },
    carHeading(T.eventBreakdown(name), c.vehicle),
    eventBars(breakdownBars(res.results, c.routes.map((r) => r.name))));
}

/** The map's fastest and eco (least-objective) routes of the comparison (the last pair found), as indices; null if there are none. */
function mapPair(routes) {
  const at = (kind) => routes.map((r, i) => (r.kind === 'map' && (r.plan || []).includes(kind) ? i : -1)).filter((i) => i >= 0).pop();
  const fast = at('fastest'), eco = at('least');
  return fast === undefined || eco === undefined ? null : { fast, eco };
}

/** The eco route against the fast route on the map: what it saves for this car and for the others, at what time cost. */
function mapSlide(rows, pair) {
  const [own] = rows;
  const line = ({ res }) => {
    const f = res.results[pair.fast].summary, e = res.results[pair.eco].summary;
    return { saved: f.energy_kj > 0 ? 100 * (f.energy_kj - e.energy_kj) / f.energy_kj : NaN, longer: 100 * (e.time_s - f.time_s) / f.time_s };
  };
  const routes = own.c.routes;
  const same = pair.fast === pair.eco;
  const ownLine = line(own);
  return el('div', { class: 'event-page', dataset: { slide: 'map' } },
    el('h2', { text: T.eventMapTitle }),
    el('p', { class: 'event-big', 'data-testid': 'event-map-verdict', text: same ? T.eventMapSame(vehicleName(own.c.vehicle)) : T.eventMapVerdict(ownLine.saved, ownLine.longer, vehicleName(own.c.vehicle)) }),
    el('p', { class: 'event-weight', text: T.eventMapRoutes(routes[pair.fast].name, routes[pair.eco].name, vehicleName(own.c.vehicle)) }),
    same || rows.length < 2 ? null : el('ul', { class: 'event-map-cars' }, rows.slice(1).map((r) => {
      const x = line(r);
      return el('li', { text: T.eventMapOther(vehicleName(r.c.vehicle), x.saved, x.longer) });
    })));
}

function summarySlide(rows, routeNames) {
  const verdictRows = rows.map(({ c, res }) => ({ name: vehicleName(c.vehicle), best: res.ranking[0].route }));
  return el('div', { class: 'event-page', dataset: { slide: 'cars' } },
    el('h2', { text: T.eventSummary }),
    el('table', { class: 'event-table' },
      el('thead', {}, el('tr', {}, el('th', { scope: 'col', text: T.eventVehicle }), routeNames.map((n) => el('th', { scope: 'col', text: T.eventKwhHead(n) })), el('th', { scope: 'col', text: T.eventGreener }))),
      el('tbody', {}, rows.map(({ c, res }) => {
        const best = res.ranking[0].index;
        return el('tr', { dataset: { vehicle: vehicleName(c.vehicle) } },
          el('th', { scope: 'row', title: c.vehicle.name }, el('div', { text: vehicleName(c.vehicle) }), el('div', { class: 'event-type', text: vehicleType(c.vehicle) })),
          res.results.map((x, i) => el('td', { class: i === best ? 'best' : null, text: T.eventKwh(x.summary.energy_kj) })),
          el('td', { class: 'event-winner', text: res.ranking[0].route }));
      }))),
    el('p', { class: 'event-verdict', text: T.eventCarsVerdict(verdictRows) }));
}

function makeSlides(cases) {
  const u = UNITS[state.units];
  const routeNames = cases[0].routes.map((r) => r.name);
  const own = cases[0];
  const rows = cases.map((c) => ({ c, res: evaluateCase(c) }));
  const out = [];
  out.push(() => el('div', { class: 'event-page event-title', dataset: { slide: 'title' } },
    el('h2', { text: T.eventTitle }),
    el('p', { class: 'event-big', text: T.eventSubtitle(routeNames, vehicleName(own.vehicle)) }),
    el('p', { class: 'event-weight', text: T.eventRankedBy(own.comp.weight, own.comp.objective) }),
    el('p', { class: 'event-help', text: T.eventHelp })));
  const [first, ...more] = rows;
  out.push(() => cardsSlide(first.c, first.res, u));
  out.push(() => breakdownSlide(first.c, first.res));
  for (const r of more) out.push(() => cardsSlide(r.c, r.res, u));
  const pair = mapPair(own.routes);
  if (pair) out.push(() => mapSlide(rows, pair));
  if (rows.length > 1) out.push(() => summarySlide(rows, routeNames));
  return out;
}

function showSlide() {
  const box = clear($('#event-slide'));
  box.append(slides[slideAt]());
  $('#event').dataset.slide = String(slideAt);
  $('#event-pos').textContent = T.slidePos(slideAt, slides.length);
  $('#event-prev').disabled = slideAt === 0;
  $('#event-next').disabled = slideAt === slides.length - 1;
  restartProgress();
}
function moveSlide(d) { const n = Math.min(slides.length - 1, Math.max(0, slideAt + d)); if (n !== slideAt) { slideAt = n; showSlide(); } }

// ---------------------------------------------------------------- the kiosk loop

function stopLoop() {
  clearTimeout(loop.timer);
  clearTimeout(loop.resumeTimer);
  loop.timer = loop.resumeTimer = null;
}

/** 'playing' (moves on every interval), 'paused' (by an input: resumes after `resume` ms of quiet) or 'held' (by the Pause button, until Play). */
function setLoop(mode) {
  stopLoop();
  loop.mode = mode;
  const box = $('#event');
  box.dataset.loop = mode;
  $('#event-loop').textContent = mode === 'playing' ? T.loopPlaying : mode === 'paused' ? T.loopPaused : T.loopHeld;
  const play = $('#event-play');
  play.textContent = mode === 'playing' ? T.loopPause : T.loopPlay;
  play.setAttribute('aria-pressed', String(mode !== 'playing'));
  if (!inEvent()) return;
  if (mode === 'playing') tick();
  else if (mode === 'paused') loop.resumeTimer = setTimeout(() => setLoop('playing'), loop.resume);
  restartProgress();
}

function tick() {
  clearTimeout(loop.timer);
  loop.timer = setTimeout(() => {
    if (!inEvent() || loop.mode !== 'playing') return;
    slideAt = (slideAt + 1) % slides.length;
    showSlide();
    tick();
  }, loop.interval);
}

/** The thin bar that fills while a slide is shown (none while paused). */
function restartProgress() {
  const bar = $('#event-progress');
  bar.classList.remove('running');
  bar.hidden = loop.mode !== 'playing';
  if (loop.mode !== 'playing') return;
  void bar.offsetWidth; // restart the CSS animation
  bar.style.animationDuration = `${loop.interval}ms`;
  bar.classList.add('running');
}

/** Any input while the loop plays pauses it; while paused, it starts the quiet time again. */
function onInput(e) {
  if (!inEvent() || loop.mode === 'held') return;
  if (e && e.target instanceof Element && e.target.closest('#event-play')) return; // its click decides
  setLoop('paused');
}

// ---------------------------------------------------------------- full screen

async function toggleFullscreen() {
  const box = $('#event');
  const note = $('#event-note');
  note.textContent = '';
  if (document.fullscreenElement) {
    try { await document.exitFullscreen(); } catch { /* already left */ }
    return;
  }
  if (box.requestFullscreen && document.fullscreenEnabled !== false) {
    // Refused, not answered within a second, or granted and left at once (some headless and
    // kiosk browsers): the fallback below.
    const asked = box.requestFullscreen({ navigationUI: 'hide' }).catch(() => {});
    await Promise.race([asked, new Promise((ok) => setTimeout(ok, 1000))]);
    if (document.fullscreenElement) return;
  }
  // Without the Fullscreen API the slides still cover the whole window; the browser's own key does the rest.
  note.textContent = T.fullscreenFallback;
}

function renderFullscreen() {
  const on = !!document.fullscreenElement;
  $('#event-fullscreen').textContent = on ? T.exitFullscreen : T.fullscreen;
  $('#event').classList.toggle('fullscreen', on);
}

/** The slides' buttons and keys, the loop's pauses and the button that presents the page's comparison. */
export function wireEvent() {
  $('#present').addEventListener('click', () => {
    if (location.hash === '#event') enterEvent(null);
    else location.hash = 'event';
  });
  $('#event-prev').addEventListener('click', () => moveSlide(-1));
  $('#event-next').addEventListener('click', () => moveSlide(1));
  $('#event-exit').addEventListener('click', exitEvent);
  $('#event-play').addEventListener('click', () => setLoop(loop.mode === 'playing' ? 'held' : 'playing'));
  $('#event-fullscreen').addEventListener('click', toggleFullscreen);
  document.addEventListener('fullscreenchange', renderFullscreen);
  // Capture: the buttons' own clicks run after, so Play still plays.
  const box = $('#event');
  for (const type of ['pointerdown', 'touchstart', 'wheel']) box.addEventListener(type, onInput, { capture: true, passive: true });
  document.addEventListener('keydown', (e) => {
    if ($('#event').hidden) return;
    if (['ArrowRight', 'PageDown', ' '].includes(e.key)) { e.preventDefault(); onInput(); moveSlide(1); }
    else if (['ArrowLeft', 'PageUp'].includes(e.key)) { e.preventDefault(); onInput(); moveSlide(-1); }
    else if (e.key === 'Escape') exitEvent();
    else if (e.key === 'f' || e.key === 'F') { onInput(); toggleFullscreen(); }
    else onInput();
  });
}
