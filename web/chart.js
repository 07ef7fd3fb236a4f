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

/** How far, px, a point left out of a line may lie from the line drawn (half the precision it is written at). */
const EPS = 0.05;

/**
 * The path of line `l` (`sx`, `sy`: data to chart coordinates, px), without
 * the points the drawing does not need: on a line, a point within EPS of
 * the straight segment drawn past it (a stretch of constant speed, grade or
 * power); on a step line, a point at the level of the one before it. The
 * drawing is the same to about a tenth of a pixel, the precision the
 * coordinates are written at, with fewer points to write, parse and paint.
 * Points whose y is not finite are skipped (the line joins across them).
 */
function linePath(l, sx, sy) {
  const n = l.x.length;
  const X = new Float64Array(n), Y = new Float64Array(n);
  let m = 0;
  for (let i = 0; i < n; i++) {
    if (!Number.isFinite(l.y[i])) continue;
    X[m] = sx(l.x[i]); Y[m] = sy(l.y[i]); m++;
  }
  if (!m) return '';
  const keep = l.step ? levels(Y, m) : sleeve(X, Y, m);
  let d = 'M' + tenth(X[0]) + ',' + tenth(Y[0]);
  for (let j = 1; j < keep.length; j++) {
    const i = keep[j];
    d += l.step ? 'H' + tenth(X[i]) + 'V' + tenth(Y[i]) : 'L' + tenth(X[i]) + ',' + tenth(Y[i]);
  }
  return d;
}

/** The points of a step line that change its level, with the first and the last. */
function levels(Y, m) {
  const keep = [0];
  for (let i = 1; i < m; i++) if (Y[i] !== Y[i - 1] || i === m - 1) keep.push(i);
  return keep;
}

/**
 * The points of a line to draw (sleeve fitting, one pass): from the last
 * point kept, the run goes on while every point since lies within EPS of
 * the segment to the newest one, which holds while the newest point's
 * direction stays in each earlier point's cone (the directions within
 * asin(EPS / distance) of it) and no point lies farther out than it.
 */
function sleeve(X, Y, m) {
  const keep = [0];
  let k = 0, open = false, ref = 0, lo = 0, hi = 0, far = 0;
  for (let i = 1; i < m; i++) {
    const dx = X[i] - X[k], dy = Y[i] - Y[k];
    const dist = Math.hypot(dx, dy);
    if (!open) {
      if (dist > EPS) {
        const w = Math.asin(EPS / dist);
        open = true; ref = Math.atan2(dy, dx); lo = -w; hi = w; far = dist;
      }
      continue;
    }
    let a = Math.atan2(dy, dx) - ref;
    if (a > Math.PI) a -= 2 * Math.PI;
    else if (a <= -Math.PI) a += 2 * Math.PI;
    if (a >= lo && a <= hi && dist >= far) {
      const w = Math.asin(EPS / dist);
      if (a - w > lo) lo = a - w;
      if (a + w < hi) hi = a + w;
      far = dist;
      continue;
    }
    // Point i leaves the run: the one before ends it and starts the next.
    k = i - 1;
    keep.push(k);
    open = false;
    i--;
  }
  if (keep[keep.length - 1] !== m - 1) keep.push(m - 1);
  return keep;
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
    root.append(svg('path', { d: linePath(l, sx, sy), fill: 'none', stroke: l.color, 'stroke-width': 1.8, class: 'series' }, svg('title', { text: l.name })));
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

// The width each chart slot (a box's n-th chart) had at the last layout,
// kept by a ResizeObserver: a redraw reads it instead of forcing a layout.
// box -> {widths: [px by slot], shown: [the figures drawn last]}
const slots = new WeakMap();
// figure -> {box, slot, make, width (drawn at), innerWidth (the window's then)}
const drawn = new WeakMap();
const watcher = typeof ResizeObserver === 'undefined' ? null : new ResizeObserver((entries) => {
  const off = [];
  for (const e of entries) {
    const c = drawn.get(e.target);
    if (!c || !e.target.isConnected) continue;
    const w = Math.floor(e.borderBoxSize?.[0]?.inlineSize ?? e.contentRect.width);
    if (!(w > 0)) continue; // not shown (the other view): its last width stays
    slots.get(c.box).widths[c.slot] = w;
    // A window resize is the page's to redraw (app.js, once it settles).
    if (w !== c.width && c.innerWidth === window.innerWidth) off.push(e.target);
  }
  // A chart drawn at another width than it got (the guess was off: the layout
  // changed with the redraw) is drawn again at its width, in the next frame.
  if (off.length) requestAnimationFrame(() => { for (const f of off) if (f.isConnected) redraw(f); });
});

function place(box, slot, make, width) {
  const fig = make(width);
  drawn.set(fig, { box, slot, make, width, innerWidth: window.innerWidth });
  slots.get(box).shown.push(fig);
  watcher?.observe(fig);
  return fig;
}

function redraw(fig) {
  const c = drawn.get(fig);
  const s = slots.get(c.box);
  const w = s.widths[c.slot];
  if (!(w > 0) || w === c.width) return;
  s.shown = s.shown.filter((f) => f !== fig);
  watcher?.unobserve(fig);
  fig.replaceWith(place(c.box, c.slot, c.make, w));
}

/**
 * Draws charts at the width each gets where it is shown: `items` is
 * `[[box, make]]`, `make(width)` the chart appended to `box`. The width is
 * the one the same slot (the box's n-th chart) had at the last layout, so a
 * redraw forces no layout; a chart whose slot changed width with the redraw
 * is drawn again in the next frame. The first time (or without
 * ResizeObserver) every chart's empty figure is placed and all are measured
 * together: one layout, not one per chart; 640 px where a box is not shown.
 */
export function fitted(items) {
  const boxes = [...new Set(items.map(([box]) => box))];
  for (const box of boxes) {
    const s = slots.get(box);
    if (s) { for (const f of s.shown) watcher?.unobserve(f); s.shown = []; }
    else slots.set(box, { widths: [], shown: [] });
  }
  const at = new Map(boxes.map((b) => [b, 0]));
  const slotOf = items.map(([box]) => { const n = at.get(box); at.set(box, n + 1); return n; });
  const known = (box, slot) => {
    const w = slots.get(box).widths;
    return w[slot] > 0 ? w[slot] : w.findLast((x) => x > 0);
  };
  let widths = items.map(([box], i) => (watcher ? known(box, slotOf[i]) : undefined));
  if (widths.some((w) => !(w > 0))) {
    const probes = items.map(([box]) => box.appendChild(el('figure', { class: 'chart-box' })));
    widths = probes.map((p) => Math.floor(p.getBoundingClientRect().width));
    probes.forEach((p) => p.remove());
    items.forEach(([box], i) => { if (widths[i] > 0) slots.get(box).widths[slotOf[i]] = widths[i]; });
  }
  // Every chart built first, then each box's attached in one insertion.
  const figs = items.map(([box, make], i) => place(box, slotOf[i], make, widths[i] > 0 ? widths[i] : 640));
  for (const box of boxes) box.append(...figs.filter((_, i) => items[i][0] === box));
}
