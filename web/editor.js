// The profile editor: sketch a route as stretches on a speed-vs-distance
// plot (drag to add a stretch: its horizontal extent is the length, the
// pointer height the speed limit), edit them in a table, see the driven
// speed and the elevation the model derives. The model turns the profile
// into nodes (route_from_profile); the editor only draws.

import { el, svg, clear } from './dom.js';
import { UNITS, num, T as PAGE, EDITOR as E } from './text.js';
import { lineChart } from './chart.js';

const W = 640, H = 240, L = 50, R = 12, T = 12, B = 30;

const r4 = (v) => Math.round(v * 1e4) / 1e4;

export class Editor {
  /**
   * @param root the section element
   * @param hooks {preview(profile) -> {route, series}|throws, apply(profile, uid), close(), units() -> 'metric'|'us', error(msg)}
   */
  constructor(root, hooks) {
    this.root = root;
    this.hooks = hooks;
    this.profile = null;
    this.uid = null;
  }

  open(profile, uid) {
    this.profile = structuredClone(profile);
    this.uid = uid;
    this.root.hidden = false;
    this.render();
    this.root.scrollIntoView({ block: 'start' });
    this.nameInput.focus();
  }

  close() {
    this.root.hidden = true;
    clear(this.root);
    this.profile = null;
    this.hooks.close();
  }

  u() { return UNITS[this.hooks.units()]; }

  render() {
    const u = this.u();
    clear(this.root);
    this.nameInput = el('input', { type: 'text', value: this.profile.name, maxlength: 200, 'aria-label': E.nameLabel, onchange: (e) => { this.profile.name = e.target.value; this.refresh(); } });
    const speeds = this.hooks.units() === 'us' ? [15, 25, 30, 35, 45, 55, 65, 75] : [20, 30, 40, 50, 60, 70, 80, 100, 120];
    this.gradeInput = el('input', { type: 'number', step: '0.5', min: '-60', max: '60', value: this.gradeInput ? this.gradeInput.value : '0', 'aria-label': E.gradeLabel });
    this.stopInput = el('input', { type: 'number', step: '1', min: '0', value: this.stopInput ? this.stopInput.value : '', placeholder: E.noStop, 'aria-label': E.stopLabel });
    this.canvas = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'draw-area', 'data-testid': 'draw-canvas', role: 'application', 'aria-label': E.canvasLabel(u) });
    this.bindDrawing();
    this.table = el('table', { class: 'stretches' });
    this.previewBox = el('div', { class: 'editor-preview' });
    this.root.append(
      el('div', { class: 'editor-head' },
        el('h2', { id: 'editor-h', text: this.uid ? E.editH : E.drawH }),
        el('label', {}, E.name, this.nameInput)),
      el('p', { class: 'muted', text: E.help(u) }),
      el('div', { class: 'row wrap' },
        el('label', {}, E.nextGrade, this.gradeInput),
        el('label', {}, E.stopAtEnd, this.stopInput),
        el('span', { class: 'muted' }, E.quickAdd),
        speeds.map((s) => el('button', { type: 'button', class: 'small', onclick: () => this.addStretch(500, s / u.speed.f), text: E.speed(s, u) }))),
      this.canvas,
      this.previewBox,
      this.table,
      el('div', { class: 'row' },
        el('button', { type: 'button', onclick: () => this.addStretch(500, 50 / 3.6) }, E.addStretch),
        el('button', { type: 'button', onclick: () => this.addHill() }, E.addHill),
        el('span', { class: 'grow' }),
        el('button', { type: 'button', class: 'primary', 'data-testid': 'editor-apply', onclick: () => this.apply() }, this.uid ? E.update : E.add),
        el('button', { type: 'button', onclick: () => this.close() }, E.cancel)),
    );
    this.refresh();
  }

  total() { return this.profile.stretches.reduce((s, x) => s + x.length_m, 0); }

  domain() {
    const u = this.u();
    const maxX = Math.max(2000, this.total() * 1.3);
    const maxV = (this.hooks.units() === 'us' ? 85 : 140) / u.speed.f;
    return { maxX, maxV };
  }

  bindDrawing() {
    const c = this.canvas;
    let drag = null;
    const toData = (ev, dom) => {
      // Through the SVG's own screen transform, so that the viewBox's
      // letterboxing (preserveAspectRatio, a max-height on a wide screen)
      // is accounted for: the pointer is where the stretch ends.
      const m = c.getScreenCTM();
      const q = m ? new DOMPoint(ev.clientX, ev.clientY).matrixTransform(m.inverse()) : { x: 0, y: 0 };
      const px = q.x, py = q.y;
      const x = ((px - L) / (W - L - R)) * dom.maxX;
      const v = (1 - (py - T) / (H - T - B)) * dom.maxV;
      return { x, v };
    };
    const snapV = (v) => {
      const f = this.u().speed.f;
      return Math.min(Math.max(5, Math.round((v * f) / 5) * 5), 200) / f;
    };
    c.addEventListener('pointerdown', (ev) => {
      if (ev.button !== 0) return;
      ev.preventDefault();
      c.setPointerCapture?.(ev.pointerId);
      const dom = this.domain();
      drag = { dom, start: toData(ev, dom) };
      this.preview = null;
    });
    c.addEventListener('pointermove', (ev) => {
      if (!drag) return;
      const p = toData(ev, drag.dom);
      const len = Math.abs(p.x - drag.start.x);
      this.preview = { len, v: snapV(p.v), dom: drag.dom };
      this.drawCanvas(drag.dom);
    });
    const end = (ev) => {
      if (!drag) return;
      const p = toData(ev, drag.dom);
      const len = Math.abs(p.x - drag.start.x);
      const dom = drag.dom;
      drag = null;
      this.preview = null;
      if (len * (W - L - R) / dom.maxX < 4) { this.drawCanvas(); return; } // a click, not a drag
      const step = dom.maxX > 20000 ? 100 : 10;
      this.addStretch(Math.max(step, Math.round(len / step) * step), snapV(p.v));
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', () => { drag = null; this.preview = null; this.drawCanvas(); });
  }

  addStretch(length_m, speed_mps) {
    const s = { length_m: Math.round(length_m * 10) / 10, speed_limit_mps: r4(speed_mps), grade_pct: Number(this.gradeInput.value) || 0 };
    const stop = this.stopInput.value.trim();
    if (stop !== '') s.stop_s = Number(stop);
    this.profile.stretches.push(s);
    this.refresh();
  }

  addHill() {
    const last = this.profile.stretches[this.profile.stretches.length - 1];
    const v = last ? last.speed_limit_mps : r4(50 / 3.6);
    this.profile.stretches.push({ length_m: 800, speed_limit_mps: v, grade_pct: 4 }, { length_m: 800, speed_limit_mps: v, grade_pct: -4 });
    this.refresh();
  }

  refresh() {
    this.drawCanvas();
    this.drawTable();
    this.drawPreview();
  }

  drawCanvas(dom = this.domain()) {
    const u = this.u();
    const c = clear(this.canvas);
    const sx = (x) => L + (x / dom.maxX) * (W - L - R);
    const sy = (v) => T + (1 - v / dom.maxV) * (H - T - B);
    const g = svg('g', { class: 'grid' });
    const vStep = this.hooks.units() === 'us' ? 10 : 20;
    for (let d = 0; d <= dom.maxV * u.speed.f + 1e-9; d += vStep) {
      const y = sy(d / u.speed.f);
      g.append(svg('line', { x1: L, x2: W - R, y1: y, y2: y }), svg('text', { x: L - 6, y: y + 4, 'text-anchor': 'end', class: 'tick', text: String(d) }));
    }
    const xs = dom.maxX * u.dist.f;
    const xStep = xs > 40 ? 10 : xs > 8 ? 2 : xs > 4 ? 1 : 0.5;
    for (let d = 0; d <= xs + 1e-9; d += xStep) {
      const x = sx(d / u.dist.f);
      g.append(svg('line', { x1: x, x2: x, y1: T, y2: H - B }), svg('text', { x, y: H - B + 16, 'text-anchor': 'middle', class: 'tick', text: num(d, xStep < 1 ? 1 : 0) }));
    }
    c.append(g, svg('text', { x: W - R, y: H - 3, 'text-anchor': 'end', class: 'axis-label', text: PAGE.xDistance(u) }),
      svg('text', { x: 4, y: 10, class: 'axis-label', text: E.yAxis(u) }));
    let x = 0;
    this.profile.stretches.forEach((s, i) => {
      const x0 = sx(x), x1 = sx(x + s.length_m), y = sy(Math.min(s.speed_limit_mps, dom.maxV));
      c.append(svg('rect', { x: x0, y, width: Math.max(1, x1 - x0), height: H - B - y, class: s.grade_pct > 0 ? 'stretch up' : s.grade_pct < 0 ? 'stretch down' : 'stretch' },
        svg('title', { text: E.stretchTitle(i, s, u) })));
      if (s.stop_s !== undefined) c.append(svg('circle', { cx: x1, cy: H - B, r: 5, class: 'stop' }, svg('title', { text: E.stopTitle(s.stop_s) })));
      x += s.length_m;
    });
    if (this.driven) {
      let d = '';
      const { dist, speed } = this.driven;
      for (let i = 0; i < dist.length; i++) d += (i ? 'L' : 'M') + sx(dist[i]).toFixed(1) + ',' + sy(speed[i]).toFixed(1);
      c.append(svg('path', { d, class: 'driven', fill: 'none' }));
    }
    if (this.preview) {
      const p = this.preview;
      const x0 = sx(x), x1 = sx(x + p.len), y = sy(Math.min(p.v, dom.maxV));
      c.append(svg('rect', { x: x0, y, width: Math.max(1, x1 - x0), height: H - B - y, class: 'stretch preview' }),
        svg('text', { x: x1, y: y - 4, 'text-anchor': 'end', class: 'tick', text: E.dragging(p, u) }));
    }
    if (!this.profile.stretches.length && !this.preview) {
      c.append(svg('text', { x: W / 2, y: H / 2, 'text-anchor': 'middle', class: 'hint', text: E.hint }));
    }
  }

  drawTable() {
    const u = this.u();
    const t = clear(this.table);
    t.append(el('caption', { class: 'muted', text: `${this.profile.stretches.length} stretches, ${num(this.total() * u.dist.f, 2)} ${u.dist.name}` }));
    t.append(el('thead', {}, el('tr', {}, E.tableHead(u).map((h) => el('th', { scope: 'col', text: h })))));
    const body = el('tbody');
    this.profile.stretches.forEach((s, i) => {
      const set = (fn) => (e) => { fn(e.target); this.refresh(); };
      const numInput = (value, label, onchange, attrs = {}) => el('input', { type: 'number', value, 'aria-label': E.ofStretch(label, i), onchange, ...attrs });
      body.append(el('tr', {},
        el('td', { text: String(i + 1) }),
        el('td', {}, numInput(String(Math.round(s.length_m * u.distShort.f * 10) / 10), E.length, set((t) => { s.length_m = Math.round((Number(t.value) / u.distShort.f) * 10) / 10; }), { step: 'any', min: 1 })),
        el('td', {}, numInput(String(Math.round(s.speed_limit_mps * u.speed.f * 10) / 10), E.limit, set((t) => { s.speed_limit_mps = r4(Number(t.value) / u.speed.f); }), { step: 'any', min: 1 })),
        el('td', {}, numInput(String(s.grade_pct), E.grade, set((t) => { s.grade_pct = Number(t.value); }), { step: '0.1' })),
        el('td', {}, el('input', { type: 'checkbox', checked: s.stop_s !== undefined, 'aria-label': E.stopOf(i), onchange: set((t) => { if (t.checked) s.stop_s = 0; else delete s.stop_s; }) })),
        el('td', {}, numInput(s.stop_s === undefined ? '' : String(s.stop_s), E.idle, set((t) => { if (t.value === '') delete s.stop_s; else s.stop_s = Number(t.value); }), { step: '1', min: 0 })),
        el('td', {},
          el('button', { type: 'button', class: 'small', 'aria-label': E.up(i), disabled: i === 0, onclick: () => { const a = this.profile.stretches; [a[i - 1], a[i]] = [a[i], a[i - 1]]; this.refresh(); } }, '↑'),
          el('button', { type: 'button', class: 'small', 'aria-label': E.del(i), onclick: () => { this.profile.stretches.splice(i, 1); this.refresh(); } }, '✕'))));
    });
    t.append(body);
  }

  drawPreview() {
    const box = clear(this.previewBox);
    this.driven = null;
    if (!this.profile.stretches.length) return;
    let res;
    try {
      res = this.hooks.preview(this.profile);
    } catch (e) {
      box.append(el('p', { class: 'inline-error', text: e.message }));
      return;
    }
    const u = this.u();
    const nodes = res.route.nodes;
    this.driven = { dist: nodes.map((n) => n.distance_m), speed: nodes.map((n) => n.speed_mps) };
    this.drawCanvas();
    box.append(el('p', { class: 'muted', text: E.driven(res.route, nodes.length, u) }));
    if (res.series) {
      box.append(lineChart({ title: E.elevation, xLabel: PAGE.xDistance(u), yLabel: E.elevationAxis(u), height: 140,
        lines: [{ name: E.elevationLine, color: '#2b8a3e', x: res.series.distance_m.map((d) => d * u.dist.f), y: res.series.elevation_m.map((e) => e * u.distShort.f) }] }));
    }
  }

  apply() {
    this.profile.name = this.nameInput.value.trim() || PAGE.drawnDefault;
    if (this.hooks.apply(structuredClone(this.profile), this.uid)) this.close();
  }
}
