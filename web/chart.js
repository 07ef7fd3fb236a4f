// SVG charts. Data arrives as column arrays already in display units; the
// chart scales and draws, it never computes model quantities.

import { svg, el } from './dom.js';
import { num } from './text.js';

function niceStep(range, ticks) {
  const raw = range / Math.max(1, ticks);
  const p = 10 ** Math.floor(Math.log10(raw || 1));
  const m = raw / p;
  return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

function extent(arrays, zero) {
  let lo = Infinity, hi = -Infinity;
  for (const a of arrays) for (const v of a) if (Number.isFinite(v)) { if (v < lo) lo = v; if (v > hi) hi = v; }
  if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
  if (zero) { lo = Math.min(lo, 0); hi = Math.max(hi, 0); }
  if (hi - lo < 1e-9) { hi += 1; lo -= zero && lo === 0 ? 0 : 1; }
  return [lo, hi];
}

/**
 * `v` to one decimal, written as `v.toFixed(1)` writes it (rounded as
 * `v × 10` is: a tie may round the other way). A path has up to 10 × 1500
 * points, and this is several times faster than toFixed.
 */
function tenth(v) {
  const n = Math.round(v * 10);
  return n >= 0 && n < 1e9 ? `${(n / 10) | 0}.${n % 10}` : v.toFixed(1);
}

/**
 * Line chart: `{title, xLabel, yLabel, lines: [{name, color, x: [], y: [], step?}], zero?, yTicks?}`.
 * `yTicks` (optional): [{value, label}] for categorical axes (gear, mode).
 */
export function lineChart({ title, xLabel, yLabel, lines, zero = false, yTicks, height = 180, width = 640 }) {
  // `width`: the width the chart is shown at, px, so that its text is drawn at its CSS size (not scaled down on a phone).
  const W = Math.max(240, width), H = height, L = 56, R = 12, T = 10, B = 34;
  const [x0, x1] = extent(lines.map((l) => l.x), false);
  let [y0, y1] = extent(lines.map((l) => l.y), zero);
  const pad = (y1 - y0) * 0.05;
  if (!yTicks) { y0 -= zero && y0 === 0 ? 0 : pad; y1 += pad; }
  else { y0 = Math.min(y0, ...yTicks.map((t) => t.value)) - 0.3; y1 = Math.max(y1, ...yTicks.map((t) => t.value)) + 0.3; }
  const sx = (v) => L + ((v - x0) / (x1 - x0 || 1)) * (W - L - R);
  const sy = (v) => T + (1 - (v - y0) / (y1 - y0 || 1)) * (H - T - B);
  const root = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart', role: 'img', 'aria-label': title });
  root.append(svg('title', { text: title }));
  const grid = svg('g', { class: 'grid' });
  const ys = yTicks || (() => {
    const st = niceStep(y1 - y0, 4), out = [];
    for (let v = Math.ceil(y0 / st) * st; v <= y1 + 1e-9; v += st) out.push({ value: v, label: num(Math.abs(v) < st / 1e6 ? 0 : v, st < 1 ? 1 : 0) });
    return out;
  })();
  for (const t of ys) {
    const y = sy(t.value);
    grid.append(svg('line', { x1: L, x2: W - R, y1: y, y2: y }), svg('text', { x: L - 6, y: y + 4, class: 'tick', 'text-anchor': 'end', text: t.label }));
  }
  const stx = niceStep(x1 - x0, 6);
  for (let v = Math.ceil(x0 / stx) * stx; v <= x1 + 1e-9; v += stx) {
    const x = sx(v);
    grid.append(svg('line', { x1: x, x2: x, y1: T, y2: H - B }), svg('text', { x, y: H - B + 16, class: 'tick', 'text-anchor': 'middle', text: num(v, stx < 1 ? 1 : 0) }));
  }
  root.append(grid);
  root.append(svg('text', { x: W - R, y: H - 4, class: 'axis-label', 'text-anchor': 'end', text: xLabel }));
  root.append(svg('text', { x: 4, y: 12, class: 'axis-label', text: yLabel }));
  for (const l of lines) {
    let d = '';
    for (let i = 0; i < l.x.length; i++) {
      if (!Number.isFinite(l.y[i])) continue;
      const X = tenth(sx(l.x[i])), Y = tenth(sy(l.y[i]));
      if (l.step && i > 0 && d) d += `H${X}V${Y}`;
      else d += (d ? 'L' : 'M') + X + ',' + Y;
    }
    root.append(svg('path', { d, fill: 'none', stroke: l.color, 'stroke-width': 1.8, class: 'series' }, svg('title', { text: l.name })));
  }
  const fig = el('figure', { class: 'chart-box' }, el('figcaption', { text: title }), root);
  if (lines.length > 1) fig.append(legend(lines));
  return fig;
}

export function legend(items) {
  return el('ul', { class: 'legend' }, items.map((l) => el('li', {}, swatch(l.color), l.name)));
}

function swatch(color) {
  const s = svg('svg', { viewBox: '0 0 10 10', class: 'swatch', 'aria-hidden': 'true' });
  s.append(svg('rect', { width: 10, height: 10, fill: color }));
  return s;
}

/**
 * Side-by-side stacked bars: `{bars: [{label, segments: [{key, name, value}]}], colors: {key: color}, unit}`.
 */
export function stackedBars({ title, bars, colors, unit, digits = 0, width = 900 }) {
  // `width` as lineChart's: on a narrow screen the labels get a smaller share, the bars keep their height.
  const W = Math.max(240, width), rowH = 30, L = Math.min(170, Math.round(W * 0.3)), R = Math.min(90, Math.round(W * 0.22)), T = 8;
  const cut = Math.max(8, Math.floor(L / 7.5));
  const H = T + bars.length * rowH + 8;
  const max = Math.max(1e-9, ...bars.map((b) => b.segments.reduce((s, g) => s + Math.max(0, g.value), 0)));
  const sx = (v) => (v / max) * (W - L - R);
  const root = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'chart bars', role: 'img', 'aria-label': title });
  root.append(svg('title', { text: title }));
  bars.forEach((b, i) => {
    const y = T + i * rowH;
    root.append(svg('text', { x: L - 8, y: y + rowH / 2 + 4, 'text-anchor': 'end', class: 'bar-label', text: b.label.length > cut ? b.label.slice(0, cut - 1) + '…' : b.label }, svg('title', { text: b.label })));
    let x = L, total = 0;
    for (const g of b.segments) {
      if (!(g.value > 0)) continue;
      const w = sx(g.value);
      root.append(svg('rect', { x: x.toFixed(2), y: y + 4, width: Math.max(0.5, w).toFixed(2), height: rowH - 10, fill: colors[g.key] || '#888' },
        svg('title', { text: `${g.name}: ${num(g.value, digits)} ${unit}` })));
      x += w; total += g.value;
    }
    root.append(svg('text', { x: x + 6, y: y + rowH / 2 + 4, class: 'tick', text: `${num(total, digits)} ${unit}` }));
  });
  const used = new Map();
  for (const b of bars) for (const g of b.segments) if (g.value > 0) used.set(g.key, g.name);
  return el('figure', { class: 'chart-box' }, el('figcaption', { text: title }), root,
    legend([...used].map(([k, name]) => ({ name, color: colors[k] || '#888' }))));
}

/**
 * Draws charts at the width each gets where it is shown: `items` is
 * `[[box, make]]`, `make(width)` the chart appended to `box`. Every chart's
 * empty figure is placed first and all are measured together, so one redraw
 * costs one layout, not one per chart (each of which would lay out the
 * charts already drawn); 640 px where a box is not shown.
 */
export function fitted(items) {
  const probes = items.map(([box]) => {
    const probe = el('figure', { class: 'chart-box' });
    box.append(probe);
    return probe;
  });
  const widths = probes.map((p) => p.getBoundingClientRect().width);
  items.forEach(([, make], i) => probes[i].replaceWith(make(widths[i] > 0 ? Math.floor(widths[i]) : 640)));
}
