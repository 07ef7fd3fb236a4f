// The "Diagnose a measured trip" view: uploads, the model's `diagnose` call,
// rendering. JS draws, Rust computes: every energy, gap and effect shown comes
// from the model's answer; this file converts units for display and adds up
// the per-window energies to plot them cumulatively.

import { el, clear, $, download } from './dom.js';
import { num, duration, kwh, fix, pct, paramText, DIAG_GROUPS as GROUPS, DIAG_CHANNELS as CHANNELS, MODE_WORDS, T, DIAG as D } from './text.js';
import { MAX_UPLOAD } from './state.js';
import { lineChart } from './chart.js';

/** A chosen file's bytes, refused over MAX_UPLOAD. */
async function readUpload(f) {
  if (f.size > MAX_UPLOAD) throw new Error(T.tooLarge(f));
  return { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) };
}
const MAX_TABLE_SHARED = 200_000; // characters of a component table a link may carry (share.js checks the same)

const MODES = MODE_WORDS.where;
const SERIES = { measured: '#1d2430', model: '#1b6ac9', corrected: '#d9480f' };

/** Scrolls the diagnosis' sentence into view when it is shown but out of the window. */
function revealHeadline() {
  const p = $('#diag-answer');
  if (p.hidden) return;
  const b = p.getBoundingClientRect();
  if (b.top < 0 || b.bottom > window.innerHeight) p.scrollIntoView({ block: 'start' });
}

/** A table section folded under its heading (details/summary), named `name` for the tests. */
const folded = (name, heading, ...kids) => el('details', { class: 'diag-fold', dataset: { testid: `fold-${name}` } },
  el('summary', {}, el('h3', { text: heading })), ...kids);

/** Appends the nodes that are there (sections may be left out). */
function add(box, ...kids) { box.append(...kids.flat().filter(Boolean)); }

const paint = () => new Promise((ok) => requestAnimationFrame(() => setTimeout(ok, 0)));

/**
 * `deps`: {call, spec(), vehicleName(), showError, clearError, persist(), units(), shown()}.
 * The inputs: `{file, bytes, kind?, text?, compact?}` per slot; `source` says where
 * the measured trip came from ('upload' | 'link' | 'storage').
 */
export class DiagnosisView {
  constructor(deps) {
    this.d = deps;
    this.inputs = { measured: null, calibrate: null, validate: null };
    // The validation trip is the way back of the measured one (both fitted together).
    this.wayBack = false;
    this.source = 'upload';
    this.result = null; // the model's answer for the current inputs and vehicle
    this.failure = null; // message when the current inputs could not be diagnosed
    this.compacts = { measured: null, calibrate: null, validate: null };
    this.compactNotes = [];
    this.ranFor = null; // JSON of the vehicle of the last run
    this.seq = 0;
    this.busy = false;
    this.running = null; // {next, source, vehicle} of the run in progress, for a stop
    this.stopped = false; // the current inputs' diagnosis was stopped by the user
    this.linkInfo = '';
    this.wire();
    this.render();
  }

  wire() {
    for (const slot of ['measured', 'calibrate', 'validate']) {
      const input = $(`#diag-${slot}-file`);
      input.addEventListener('change', async () => {
        const files = [...input.files];
        input.value = '';
        if (files.length) await this.upload(slot, files);
      });
    }
    const back = $('#diag-validate-way-back');
    back.addEventListener('change', () => {
      this.wayBack = back.checked;
      if (this.inputs.measured && this.inputs.validate) this.run(this.inputs, this.source);
      else this.d.persist();
    });
    const more = $('#diag-calibrate-add-file');
    more.addEventListener('change', async () => {
      const files = [...more.files];
      more.value = '';
      if (files.length) await this.addCalibration(files);
    });
    const panel = $('#diag-input-panel');
    panel.addEventListener('dragover', (e) => { e.preventDefault(); panel.classList.add('dragging'); });
    panel.addEventListener('dragleave', () => panel.classList.remove('dragging'));
    panel.addEventListener('drop', (e) => {
      e.preventDefault();
      panel.classList.remove('dragging');
      const files = [...(e.dataTransfer?.files || [])];
      if (files.length) this.upload('measured', files);
    });
  }

  /** What a share link / localStorage carries, or null. */
  shareable({ extras = true } = {}) {
    const m = this.inputs.measured;
    if (!m) return null;
    let measured;
    if (m.kind === 'table' && m.text.length <= MAX_TABLE_SHARED) measured = { kind: 'table', file: m.file, text: m.text };
    else if (this.compacts.measured) measured = { kind: 'trip', file: m.file, compact: this.compacts.measured };
    else return null;
    const out = { measured };
    if (extras) {
      for (const slot of ['calibrate', 'validate']) if (this.inputs[slot] && this.compacts[slot]) out[slot] = { file: this.inputs[slot].file, compact: this.compacts[slot] };
      if (out.validate && this.wayBack) out.wayBack = true;
    }
    // The calibration also goes in as its result (the model's fitted constants, about 2 KB), so the
    // link opens calibrated exactly as here: with its trip left out for the 16 KB, or re-read from
    // the trip's 1 Hz copy (which may calibrate slightly otherwise). The trip, when in, serves another vehicle.
    const cal = this.inputs.calibrate;
    if (cal?.calibrated) out.calibrated = { file: cal.file, state: cal.calibrated };
    // Stopped by the user: a reload or a link shows it stopped, and does not start it again by itself.
    if (this.stopped && !this.result) out.stopped = true;
    return out;
  }

  /**
   * `files`: one trip file, or a log and the GPX track of the same trip (paired
   * by the model); for the calibration, also several trips of the car (joined
   * end to end by the model, and calibrated on together).
   */
  async upload(slot, files) {
    this.d.clearError();
    let item;
    try {
      const several = (n) => D.severalFiles(n, slot === 'calibrate');
      if (files.length > 2 && slot !== 'calibrate') throw new Error(several(files.length));
      const all = await Promise.all(files.map(readUpload));
      // Which of them is a GPX track: the model's rule (`route_format`).
      const head = (x) => new TextDecoder().decode(x.bytes.subarray(0, 512));
      const isTrack = await Promise.all(all.map(async (x) => (await this.d.callDiagnosis('route_format', x.name, head(x))) === 'gpx'));
      const tracks = all.filter((_, i) => isTrack[i]);
      if (all.length === 1) item = { file: all[0].name, bytes: all[0].bytes };
      else if (slot === 'calibrate' && tracks.length === 0) {
        const text = await this.d.callDiagnosis('join_trips', all);
        item = { file: all.map((x) => x.name).join(' + '), bytes: new TextEncoder().encode(text) };
      } else {
        if (all.length > 2) throw new Error(several(all.length));
        if (tracks.length !== 1) throw new Error(D.notAPair(all.map((x) => x.name)));
        const [track, log] = isTrack[0] ? all : [all[1], all[0]];
        const text = await this.d.callDiagnosis('pair_track', log.name, log.bytes, track.name, track.bytes);
        item = { file: `${log.name} + ${track.name}`, bytes: new TextEncoder().encode(text) };
      }
    } catch (e) { this.d.showError(e.message); return; }
    await this.use(slot, item);
  }

  /** More calibration trips, joined after the ones already there (by the model, as `upload` joins). */
  async addCalibration(files) {
    this.d.clearError();
    const have = this.inputs.calibrate;
    if (!have?.bytes) return this.upload('calibrate', files);
    let item;
    try {
      const all = [{ name: have.file, bytes: have.bytes }, ...(await Promise.all(files.map(readUpload)))];
      const text = await this.d.callDiagnosis('join_trips', all);
      item = { file: all.map((x) => x.name).join(' + '), bytes: new TextEncoder().encode(text) };
    } catch (e) { this.d.showError(e.message); return; }
    await this.use('calibrate', item);
  }

  /** Goes on with a slot's new input: kept for later without a measured trip, else diagnosed. */
  async use(slot, item) {
    const next = { ...this.inputs, [slot]: item };
    if (!next.measured) {
      // A calibration or validation trip before the measured one: keep it for later.
      this.inputs = next;
      this.compacts[slot] = null;
      this.render();
      return;
    }
    await this.run(next, slot === 'measured' ? 'upload' : this.source, { keepOnError: true, reveal: true });
  }

  remove(slot) {
    this.d.clearError();
    const next = { ...this.inputs, [slot]: null };
    if (slot === 'measured' || !next.measured) {
      if (this.busy) this.d.cancelDiagnosis();
      this.seq++;
      this.setBusy(false);
      this.inputs = next;
      this.result = null; this.failure = null; this.stopped = false; this.compactNotes = [];
      this.compacts[slot] = null;
      this.render();
      this.d.persist();
      return;
    }
    this.run(next, this.source, { keepOnError: true });
  }

  /** Opens a diagnosis from a link or localStorage (`shared` as share.js decodes it); never throws. */
  async load(shared, source, what) {
    if (this.busy) this.d.cancelDiagnosis();
    this.seq++;
    this.setBusy(false);
    this.result = null; this.failure = null; this.stopped = false; this.compactNotes = [];
    this.compacts = { measured: null, calibrate: null, validate: null };
    this.inputs = { measured: null, calibrate: null, validate: null };
    this.source = source;
    this.wayBack = Boolean(shared?.wayBack);
    if (!shared) { this.ranFor = null; this.render(); return true; }
    const next = { measured: null, calibrate: null, validate: null };
    const enc = new TextEncoder();
    try {
      // The link's compact copies stay as they are (fixedCompact), so sharing again gives the same link.
      const m = shared.measured;
      if (m.kind === 'table') next.measured = { file: m.file, kind: 'table', text: m.text, bytes: enc.encode(m.text) };
      else next.measured = { file: m.file, kind: 'trip', fixedCompact: m.compact, bytes: enc.encode(await this.d.callDiagnosis('compact_trip_csv', m.compact)) };
      for (const slot of ['calibrate', 'validate']) {
        const t = shared[slot];
        if (t) next[slot] = { file: t.file, fixedCompact: t.compact, bytes: enc.encode(await this.d.callDiagnosis('compact_trip_csv', t.compact)) };
      }
      // The calibration's result: with its trip, or alone when the link had no room for the trip.
      if (shared.calibrated) next.calibrate = { ...(next.calibrate || { file: shared.calibrated.file }), calibrated: shared.calibrated.state };
    } catch (e) {
      this.failure = e.message;
      this.render();
      this.d.showError(D.tripUnreadable(what, e.message));
      return false;
    }
    if (shared.stopped) {
      // The user stopped it before it finished: the trips are back in their slots, and one click runs it.
      const compacts = {};
      for (const k of ['measured', 'calibrate', 'validate']) compacts[k] = next[k]?.fixedCompact || null;
      Object.assign(this, { inputs: next, result: null, failure: null, stopped: true, compacts, compactNotes: [], ranFor: JSON.stringify(this.d.spec()) });
      this.render();
      return true;
    }
    return this.run(next, source, { what });
  }

  /** Re-runs when the vehicle changed since the last run. */
  vehicleChanged() {
    if (!this.inputs.measured) return;
    if (JSON.stringify(this.d.spec()) === this.ranFor) return;
    this.run(this.inputs, this.source);
  }

  /**
   * Diagnoses `next` with the page's vehicle. On success the inputs are committed;
   * on failure too (the trip is kept to try another vehicle), unless `keepOnError`:
   * an upload that fails leaves the previous inputs and diagnosis as they were.
   */
  async run(next, source, { keepOnError = false, what = null, reveal = false } = {}) {
    // A run still going is for inputs no longer wanted: stop it (the model runs in a worker).
    if (this.busy) this.d.cancelDiagnosis();
    const seq = ++this.seq;
    const vehicle = this.d.spec();
    this.running = { next, source, vehicle };
    this.setBusy(true, next.measured.file);
    await paint();
    if (seq !== this.seq) return false;
    const slots = ['measured', 'calibrate', 'validate'];
    let res;
    const compacts = { measured: null, calibrate: null, validate: null };
    const notes = [];
    try {
      const req = { vehicle, measured_file: next.measured.file };
      // A component table (`route,quantity,measured`) names drive cycles: the
      // bundled ones go with every request, and the model reads what it is.
      req.routes = await bundledCycles();
      if (seq !== this.seq) return false;
      if (next.calibrate) req.calibrate_file = next.calibrate.file;
      // The model uses the calibration's result when it is for this vehicle, else calibrates on the trip.
      if (next.calibrate?.calibrated) req.calibrated = next.calibrate.calibrated;
      if (next.validate) req.validate_file = next.validate.file;
      if (next.validate && this.wayBack) req.validate_way_back = true;
      res = await this.d.callDiagnosis('diagnose', req, next.measured.bytes, next.calibrate?.bytes, next.validate?.bytes);
      for (const k of slots) if (next[k]?.fixedCompact) compacts[k] = next[k].fixedCompact;
      if (!compacts.measured && res.kind === 'trip') compacts.measured = res.compact;
      // The model makes the calibration and validation trips' compact copies (for the share link) with the diagnosis.
      for (const slot of ['calibrate', 'validate']) if (next[slot] && !compacts[slot]) compacts[slot] = res[`${slot}_compact`] || null;
      for (const [slot, msg] of res.compact_errors || []) {
        if (next[slot] && !compacts[slot]) notes.push(D.noCompact(slot, msg));
      }
      if (res.kind === 'table' && next.validate) notes.push(D.tableNoValidation);
    } catch (e) {
      if (seq !== this.seq) return false;
      const named = slots.some((k) => next[k] && e.message.includes(next[k].file));
      const msg = named ? e.message : T.inFile(next.measured.file, e.message);
      this.setBusy(false);
      if (keepOnError) {
        // A file that could not be diagnosed is not taken: what was shown stays.
        this.d.showError(msg);
        this.render();
        return false;
      }
      // Keep the trip (and its last compact copy) so another vehicle can be tried and the link still carries it.
      Object.assign(this, { inputs: next, source, result: null, failure: msg, stopped: false, compacts: this.keptCompacts(next), compactNotes: [], ranFor: JSON.stringify(vehicle) });
      this.d.showError(what ? D.notRun(what, msg) : msg);
      this.render();
      this.d.persist();
      this.keepTrips(this.seq, vehicle);
      return false;
    }
    if (seq !== this.seq) return false;
    // The calibration's result stays with its trip, for a link that has no room for the trip.
    if (next.calibrate && res.calibrated) next = { ...next, calibrate: { ...next.calibrate, calibrated: res.calibrated } };
    // What the model read decides how a link carries it: a component table as its text, a trip as its 1 Hz copy.
    if (res.kind === 'table' && next.measured.kind !== 'table') next = { ...next, measured: { ...next.measured, kind: 'table', text: new TextDecoder('utf-8').decode(next.measured.bytes) } };
    else if (res.kind === 'trip' && next.measured.kind !== 'trip') next = { ...next, measured: { ...next.measured, kind: 'trip' } };
    Object.assign(this, { inputs: next, source, result: res, failure: null, stopped: false, compacts, compactNotes: notes, ranFor: JSON.stringify(vehicle) });
    this.setBusy(false);
    this.render();
    // The answer to an upload is its sentence: brought into view when the upload scrolled it out (a phone's uploads are below it).
    if (reveal) revealHeadline();
    this.d.persist();
    return true;
  }

  /** The compact copies `next` keeps without a new result: a link's own, or the last one of a trip still in its slot. */
  keptCompacts(next) {
    const out = {};
    for (const k of ['measured', 'calibrate', 'validate']) out[k] = next[k]?.fixedCompact || (next[k] && next[k] === this.inputs[k] ? this.compacts[k] : null);
    return out;
  }

  /**
   * Stops the diagnosis in progress (the user's Stop): its inputs are kept,
   * with no result, and can be diagnosed again with one click.
   */
  stop() {
    if (!this.busy || !this.running) return;
    const { next, source, vehicle } = this.running;
    this.d.cancelDiagnosis();
    this.seq++;
    this.setBusy(false);
    Object.assign(this, { inputs: next, source, result: null, failure: null, stopped: true, compacts: this.keptCompacts(next), compactNotes: [], ranFor: JSON.stringify(vehicle) });
    this.render();
    // The Stop button is gone with the busy line: keep the keyboard where the next step is.
    $('#diagnosis [data-testid=diag-again]')?.focus();
    this.d.persist();
    this.keepTrips(this.seq, vehicle);
  }

  /**
   * A diagnosis stopped (or failed) before its result has no 1 Hz copies of
   * the trips it was given, and a link or a reload carries a trip only as
   * one: the model makes them now, without diagnosing (fast), so that
   * nothing the user uploaded is lost. Best effort: a trip the model cannot
   * read stays out, as its error already said. `seq`: the run they are for.
   */
  async keepTrips(seq, vehicle) {
    const next = this.inputs;
    if (!next.measured) return;
    const missing = ['measured', 'calibrate', 'validate'].filter((k) => next[k] && !this.compacts[k] && !(k === 'measured' && next.measured.kind === 'table'));
    if (!missing.length) return;
    let res;
    try {
      const req = { vehicle, measured_file: next.measured.file };
      if (next.calibrate) req.calibrate_file = next.calibrate.file;
      if (next.validate) req.validate_file = next.validate.file;
      res = await this.d.callDiagnosis('compact_trips', req, next.measured.bytes, next.calibrate?.bytes, next.validate?.bytes);
    } catch { return; }
    if (seq !== this.seq || this.inputs !== next || this.busy) return;
    if (res.kind === 'table' && next.measured.kind !== 'table') {
      this.inputs = { ...next, measured: { ...next.measured, kind: 'table', text: new TextDecoder('utf-8').decode(next.measured.bytes) } };
    } else if (res.kind === 'trip' && next.measured.kind !== 'trip') {
      this.inputs = { ...next, measured: { ...next.measured, kind: 'trip' } };
    }
    const made = { measured: res.compact, calibrate: res.calibrate_compact, validate: res.validate_compact };
    this.compacts = { ...this.compacts };
    for (const k of missing) if (made[k]) this.compacts[k] = made[k];
    this.d.persist();
  }

  setBusy(on, file) {
    this.busy = on;
    if (!on) this.running = null;
    const box = $('#diagnosis');
    box.setAttribute('aria-busy', on ? 'true' : 'false');
    if (on) box.dataset.state = 'busy';
    const status = clear($('#diag-status'));
    if (on) {
      status.append(D.diagnosing(file, this.d.vehicleName()));
      // Without workers the model runs on the page's own thread: nothing could take the click.
      if (this.d.canStop()) status.append(el('button', { type: 'button', class: 'small', dataset: { testid: 'diag-stop' }, onclick: () => this.stop() }, D.stop));
    }
    // A first trip: the box says it is coming instead of asking for one.
    if (on && !this.inputs.measured) this.render();
    $('#diag-input-panel').classList.toggle('busy', on);
  }

  setLinkInfo(text) {
    this.linkInfo = text;
    const p = $('#diag-link-info');
    if (p) p.textContent = text;
  }

  // ---------------------------------------------------------------- rendering

  /** The diagnosis in one sentence, above the page (the model's `headline`), while this view is shown. */
  renderHeadline() {
    const p = $('#diag-answer');
    const d = this.result?.diagnosis;
    const text = d?.headline ? D.headline(d.headline) : '';
    // Each "± 0.1 kW" kept on one line (the text itself is unchanged).
    p.replaceChildren(...text.split(/(± [\d.,]+ ?[^\s;,)]*)/).map((part, i) => (i % 2 ? el('span', { class: 'nobr', text: part }) : part)));
    p.hidden = !text || !this.d.shown?.();
    p.classList.toggle('ok', d?.verdict === 'none');
    p.classList.toggle('unexplained', d?.verdict === 'unexplained');
    p.classList.toggle('found', Boolean(d) && d.verdict !== 'none' && d.verdict !== 'unexplained');
  }

  render() {
    this.renderInputs();
    this.renderHeadline();
    const box = clear($('#diagnosis'));
    if (!this.busy) box.dataset.state = this.result ? 'done' : this.stopped ? 'stopped' : this.failure ? 'error' : 'empty';
    if (!this.inputs.measured && this.busy && this.running) {
      add(box, el('p', { class: 'muted', text: D.resultComing(this.running.next.measured.file) }));
      return;
    }
    if (!this.inputs.measured) {
      add(box, el('p', { class: 'muted', text: D.empty }));
      return;
    }
    if (!this.result && this.stopped) {
      add(box, el('p', {}, el('strong', { text: D.stoppedLead }), D.stopped(this.inputs.measured.file),
        el('button', { type: 'button', dataset: { testid: 'diag-again' }, onclick: () => this.run(this.inputs, this.source) }, D.again)));
      add(box, el('p', { id: 'diag-link-info', class: 'muted small-text', dataset: { testid: 'diag-link-info' }, text: this.linkInfo }));
      return;
    }
    if (!this.result) {
      add(box, el('p', { class: 'diag-failed' }, el('strong', { text: D.failedLead }), el('span', { text: this.failure || '' })),
        el('p', { class: 'muted', text: D.failedHelp }));
      return;
    }
    const res = this.result;
    if (res.kind === 'table') this.renderTable(box, res.diagnosis);
    else this.renderTrip(box, res.diagnosis);
  }

  renderInputs() {
    $('#diag-validate-way-back').checked = this.wayBack;
    for (const slot of ['measured', 'calibrate', 'validate']) {
      const at = clear($(`#diag-${slot}-name`));
      const item = this.inputs[slot];
      if (!item) continue;
      at.append(el('span', { class: 'file-name', text: item.file }));
      if (slot === 'measured' && this.source !== 'upload') at.append(el('span', { class: 'muted', text: this.source === 'link' ? ' (the 1 Hz copy in the link)' : ' (the 1 Hz copy saved in this browser)' }));
      const constantsOnly = slot === 'calibrate' && !item.bytes;
      if (constantsOnly) at.append(el('span', { class: 'muted', dataset: { testid: 'calibrate-constants-only' }, text: D.constantsOnly(this.source === 'link') }));
      at.append(' ', el('button', { type: 'button', class: 'small', 'aria-label': T.removeLabel(item.file), onclick: () => this.remove(slot) }, T.remove));
      if (slot === 'calibrate' && !constantsOnly) at.append(' ', el('button', { type: 'button', class: 'small', dataset: { testid: 'calibrate-add' }, onclick: () => $('#diag-calibrate-add-file').click() }, D.addTrip));
    }
  }

  verdictBlock(d) {
    const others = d.verdict_effects.filter((n) => n !== d.verdict);
    let words;
    if (d.verdict === 'none') words = D.verdictNone;
    else if (d.verdict === 'unexplained') words = D.verdictUnexplained;
    else words = D.verdictWords(d.verdict_words, others);
    const ties = d.verdict_ties || [];
    if (ties.length) words += D.verdictTies(ties, d.verdict_hint);
    const cls = d.verdict === 'none' ? 'verdict ok' : d.verdict === 'unexplained' ? 'verdict unexplained' : 'verdict found';
    return el('div', { class: cls },
      el('p', { class: 'verdict-line', dataset: { testid: 'diagnosis-verdict' } }, el('span', { class: 'muted', text: D.verdictLead }), el('strong', { class: 'verdict-name', text: d.verdict }), el('span', { text: D.dashThen(words) })),
      (d.verdict_params || []).length ? el('p', { class: 'verdict-fitted', dataset: { testid: 'verdict-fitted' } }, el('span', { class: 'muted', text: D.fittedLead }), D.params(d.verdict_params, paramText, d.verdict_params_where)) : null,
      el('p', { class: 'verdict-reason', text: D.why(d.verdict_reason) }),
      this.wayBackLine(d));
  }

  /** With the way back: what the two trips say together, next to the one trip's verdict. */
  wayBackLine(d) {
    const j = d.validation?.out_and_back;
    if (!j) return null;
    const fitted = D.params(j.params || [], paramText);
    const same = j.verdict === d.verdict;
    return el('p', { class: 'verdict-way-back', dataset: { testid: 'verdict-way-back' } },
      el('span', { class: 'muted', text: D.wayBackLead }), el('strong', { text: j.verdict }),
      fitted ? D.inParens(fitted) : '', same ? D.wayBackSame : D.wayBackOther);
  }

  /** The gap split at the motor shaft (a BEV log with its motor torque): both sides, and each side's candidates. */
  shaftBlock(s) {
    const row = (label, side, part) => el('tr', { dataset: { side: label } },
      el('th', { scope: 'row', text: D.shaftSide[label] }),
      el('td', { text: fix(side.measured_kj, 0) }),
      el('td', { text: fix(side.simulated_kj, 0) }),
      el('td', { text: pct(side.gap_before_pct) }),
      el('td', { text: fix(part, 0) }),
      el('td', {}, el('strong', { class: 'side-verdict', text: side.verdict }), side.verdict_params.length ? el('span', { class: 'muted', text: ` ${side.verdict_params.map((p) => paramText(p)).join(', ')}` }) : null),
      el('td', { text: pct(side.gap_after_pct) }));
    const details = (label, side) => el('details', { class: 'shaft-side' }, el('summary', { text: D.sideCandidates(label) }), this.candidatesTable(side.effects, side.verdict_effects, side.verdict_ties || []));
    return el('div', { dataset: { testid: 'shaft' } },
      el('p', { class: 'muted small-text', text: D.shaftHelp }),
      el('div', { class: 'table-wrap' }, el('table', { class: 'diag-table' },
        el('thead', {}, el('tr', {}, D.shaftHead.map((c) => el('th', { scope: 'col', text: c })))),
        el('tbody', {}, row('road', s.road, s.road_part_kj), row('powertrain', s.powertrain, s.powertrain_part_kj)))),
      details(D.roadSide, s.road), details(D.powertrainSide, s.powertrain));
  }

  energyCards(d) {
    return el('div', { class: 'diag-cards' },
      el('div', { class: 'diag-card' }, el('div', { class: 'muted', text: D.measured }), el('div', { class: 'diag-num', text: D.kwh3(d.measured_kj) })),
      el('div', { class: 'diag-card' }, el('div', { class: 'muted', text: D.model }), el('div', { class: 'diag-num', text: D.kwh3(d.simulated_kj) })),
      el('div', { class: 'diag-card' }, el('div', { class: 'muted', text: D.gapBefore }), el('div', { class: 'diag-num', dataset: { testid: 'gap-before' }, text: pct(d.gap_before_pct) })),
      el('div', { class: 'diag-card' }, el('div', { class: 'muted', text: d.verdict_behind_shaft ? D.gapAfterShaft : D.gapAfter }), el('div', { class: 'diag-num', dataset: { testid: 'gap-after' }, text: pct(d.gap_after_pct) })));
  }

  sourceLine() {
    if (this.source === 'link') return el('p', { class: 'diag-source', dataset: { testid: 'diag-source' }, text: D.fromLink });
    if (this.source === 'storage') return el('p', { class: 'diag-source', dataset: { testid: 'diag-source' }, text: D.fromStorage });
    return null;
  }

  renderTrip(box, d) {
    const u = this.d.units();
    const facts = [D.distance(d.distance_m, u), D.minutes(d.duration_s), CHANNELS[d.channel] || d.channel];
    if (d.mean_ambient_c !== null && d.mean_ambient_c !== undefined) facts.push(D.ambient(d.mean_ambient_c));
    // How the file was read, where nothing needs attention (its text encoding): a quiet fact, not a note.
    facts.push(...(d.facts || []));
    add(box, 
      el('h3', { class: 'diag-trip' }, el('span', { text: d.trip })),
      el('p', { class: 'muted' }, el('span', { text: this.inputs.measured.file }), D.tripFacts(this.d.vehicleName(), facts)),
      this.sourceLine(),
      this.verdictBlock(d),
      this.energyCards(d));
    // charts: cumulative energy along the trip, and the per-window gap
    const w = d.windows;
    const x = w.end_time_s.map((t) => t / 60);
    const cum = (a) => { let s = 0; return a.map((v) => kwh(s += v)); };
    const gap = (a, b) => a.map((v, i) => v - b[i]);
    add(box, el('div', { class: 'plots' },
      lineChart({ title: D.cumTitle, xLabel: D.timeAxis, yLabel: 'kWh', zero: true, lines: [
        { name: D.line.measured, color: SERIES.measured, x, y: cum(w.measured_kj) },
        { name: D.line.model, color: SERIES.model, x, y: cum(w.simulated_kj) },
        { name: D.line.corrected, color: SERIES.corrected, x, y: cum(w.corrected_kj) },
      ] }),
      lineChart({ title: D.gapTitle(w.end_time_s.length > 1 ? num(w.end_time_s[1] - w.end_time_s[0], 0) : 10), xLabel: D.timeAxis, yLabel: 'kJ', zero: true, lines: [
        { name: D.line.gap, color: SERIES.model, x, y: gap(w.measured_kj, w.simulated_kj), step: true },
        { name: D.line.gapCorrected, color: SERIES.corrected, x, y: gap(w.measured_kj, w.corrected_kj), step: true },
      ] })));
    if (d.shaft) add(box, el('h3', { text: D.shaftH }), this.shaftBlock(d.shaft));
    // The tables, folded below the sentence, the verdict and the plots.
    add(box, folded('where', D.whereH, this.whereTable(d)));
    add(box, folded('candidates', d.verdict_behind_shaft ? D.candidatesShaftH : D.candidatesH, this.candidatesTable(d.effects, d.verdict_effects, d.verdict_ties || []),
      el('p', { class: 'muted small-text', text: D.foldsWindows(d.n_folds, d.n_windows || w.end_time_s.length) })));
    this.extras(box, d);
  }

  whereTable(d) {
    const body = el('tbody');
    let group = null;
    for (const r of d.where) {
      if (r.group !== group) {
        group = r.group;
        body.append(el('tr', { class: 'group' }, el('th', { colspan: 7, scope: 'colgroup', text: GROUPS[group] || group })));
      }
      body.append(el('tr', { dataset: { group: r.group } },
        el('th', { scope: 'row', text: r.group === 'mode' ? MODES[r.regime] || r.regime : r.regime }),
        el('td', { text: duration(r.time_s) }),
        el('td', { text: fix(r.measured_kj, 0) }),
        el('td', { text: fix(r.simulated_kj, 0), title: Math.abs(r.correction_kj || 0) >= 0.5 ? D.discrepancy(r.correction_kj) : null }),
        el('td', { text: fix(r.residual_kj, 0) }),
        el('td', { text: pct(r.gap_share_pct) }),
        el('td', { text: fix(r.residual_after_heldout_kj ?? r.residual_after_kj, 0) })));
    }
    return el('div', {}, el('p', { class: 'muted small-text', text: D.whereHelp }),
      el('div', { class: 'table-wrap' }, el('table', { class: 'diag-table', dataset: { testid: 'where' } },
      el('thead', {}, el('tr', {}, D.whereHead.map((c) => el('th', { scope: 'col', text: c })))),
      body)));
  }

  candidatesTable(effects, verdictEffects, ties = []) {
    const chosen = [...verdictEffects].sort().join('+');
    const body = el('tbody', {}, effects.map((e, i) => {
      const names = e.params.length ? e.params : [{ name: e.name, magnitude: e.magnitude, uncertainty: e.uncertainty, unit: e.unit, at_bound: e.at_bound }];
      const isChosen = chosen && names.map((p) => p.name).sort().join('+') === chosen;
      const bound = names.filter((p) => p.at_bound).map((p) => p.name);
      return el('tr', { class: isChosen ? 'chosen' : null, dataset: { effect: e.name } },
        el('td', { class: 'idx', text: String(i + 1) }),
        el('th', { scope: 'row' }, el('span', { class: 'effect-name' }, e.name.split('+').map((n, k) => (k ? ['+', el('wbr'), n] : n))), isChosen ? el('span', { class: 'badge', text: D.verdictBadge }) : null,
          ties.includes(e.name) ? el('span', { class: 'badge tie', title: D.tieTitle, text: D.tie, dataset: { testid: 'tie' } }) : null),
        el('td', { class: 'mag', dataset: { label: D.magnitude } }, names.map((p) => el('div', { class: 'param' }, names.length > 1 ? el('span', { class: 'muted', text: D.paramLead(p.name) }) : null, el('span', { text: paramText(p) })))),
        el('td', { dataset: { label: D.candidatesHead[3] }, text: D.percent0(e.fit_improvement_pct) }),
        el('td', { dataset: { label: D.candidatesHead[4] }, title: D.zTitle, text: e.heldout_z == null ? '–' : fix(e.heldout_z, 1) }),
        el('td', { dataset: { label: D.candidatesHead[5] }, text: pct(e.heldout_gap_after_pct) }),
        el('td', { class: bound.length || e.at_bound ? 'at-bound' : 'no-bound', text: bound.length || e.at_bound ? D.atBound(bound.length && names.length > 1 ? bound : []) : '' }));
    }));
    return el('div', { class: 'table-wrap' }, el('table', { class: 'diag-table candidates', dataset: { testid: 'candidates' } },
      el('thead', {}, el('tr', {}, D.candidatesHead.map((c) => el('th', { scope: 'col', text: c })))),
      body));
  }

  extras(box, d) {
    const lines = [];
    if (d.calibration) {
      const c = d.calibration;
      lines.push(el('p', { class: 'diag-extra', dataset: { testid: 'calibration' } },
        el('strong', { text: D.calibratedLead }), el('span', { class: 'file-name', text: c.trip }), ': ',
        // Stages apply in turn: an effect fitted again later acts on top of its first fit.
        c.effects.length ? c.effects.map((p, i) => D.stage(p, paramText(p), c.effects.slice(0, i).some((q) => q.name === p.name))).join('; ') : D.noEffect,
        // Without a discrepancy term, the calibrated model's mean power error on that trip (the core's `closing_w`).
        Number.isFinite(c.closing_w) ? D.closing(c.closing_w) : '',
        D.calibrationGap(c)));
      if (c.shaft_effects?.length) lines.push(el('p', { class: 'diag-extra', dataset: { testid: 'calibration-shaft' } }, el('strong', { text: D.shaftLead }), c.shaft_effects.map((p) => D.stage(p, paramText(p), false)).join('; '), '.'));
      if (c.notes?.length) lines.push(el('ul', { class: 'diag-extra-notes', dataset: { testid: 'calibration-notes' } }, c.notes.map((n) => el('li', { text: n }))));
    }
    if (d.validation) {
      const v = d.validation;
      lines.push(el('p', { class: 'diag-extra', dataset: { testid: 'validation' } },
        el('strong', { text: D.validatedLead }), el('span', { class: 'file-name', text: v.trip }),
        D.validation(v),
        (v.by_regime || []).length ? D.byRegime(v.by_regime) : ''));
      if (v.carry_text) lines.push(el('p', { class: `diag-extra carry ${v.carry || ''}`, dataset: { testid: 'validation-carry' } }, D.sentence(v.carry_text)));
      // Both trips fitted together as one road out and back (the core's sentence).
      if (v.out_and_back) lines.push(el('p', { class: 'diag-extra', dataset: { testid: 'validation-out-and-back' } }, el('strong', { text: D.outAndBackLead }), D.sentence(v.out_and_back.text)));
      if (v.out_and_back_at_shaft) lines.push(el('p', { class: 'diag-extra', dataset: { testid: 'validation-out-and-back-shaft' } }, el('strong', { text: D.outAndBackShaftLead }), D.sentence(v.out_and_back_at_shaft.text)));
    }
    if (lines.length) add(box, el('h3', { text: D.extrasH }), ...lines);
    this.notes(box, d);
  }

  notes(box, d) {
    const all = [...(d.notes || []), ...this.compactNotes];
    if (all.length) add(box, el('h3', { text: D.notesH }), el('ul', { class: 'diag-notes' }, all.map((n) => el('li', { text: n }))));
    // Keep the result: the report is what `ecoroute diagnose --json` prints; the trip is the 1 Hz copy a link carries.
    const base = (this.inputs.measured?.file || 'trip').split(' + ')[0].replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_');
    const compact = this.compacts.measured;
    add(box, el('p', { class: 'diag-downloads' },
      el('button', { type: 'button', class: 'small', dataset: { testid: 'diag-download-report' }, onclick: () => download(`${base}-diagnosis.json`, JSON.stringify(d, null, 2) + '\n') }, D.downloadReport),
      compact ? [' ', el('button', { type: 'button', class: 'small', dataset: { testid: 'diag-download-trip' }, onclick: async () => {
        try { download(`${base}-1hz.csv`, await this.d.callDiagnosis('compact_trip_csv', compact), 'text/csv'); } catch (e) { this.d.showError(e.message); }
      } }, D.downloadTrip)] : null));
    add(box, el('p', { id: 'diag-link-info', class: 'muted small-text', dataset: { testid: 'diag-link-info' }, text: this.linkInfo }));
  }

  renderTable(box, d) {
    add(box, 
      el('h3', { class: 'diag-trip' }, el('span', { text: D.tableH(d.file) })),
      el('p', { class: 'muted', text: D.tableFacts(this.d.vehicleName(), d.rows.length) }),
      this.sourceLine(),
      this.verdictBlock(d),
      this.energyCards(d));
    const body = el('tbody', {}, d.rows.map((r) => el('tr', {},
      el('th', { scope: 'row', text: r.route }),
      el('td', { class: 'left', text: r.quantity }),
      el('td', { text: num(r.measured_kwh, 3) }),
      el('td', { text: num(r.simulated_kwh, 3) }),
      el('td', { text: num(r.corrected_kwh, 3) }),
      el('td', { text: pct(r.gap_pct) }),
      el('td', { text: pct(r.gap_after_pct) }))));
    add(box, folded('rows', D.rowsH, el('div', { class: 'table-wrap' }, el('table', { class: 'diag-table', dataset: { testid: 'rows' } },
      el('thead', {}, el('tr', {}, D.rowsHead.map((c) => el('th', { scope: 'col', text: c })))),
      body))));
    add(box, folded('candidates', D.candidatesH, this.candidatesTable(d.effects, d.verdict_effects, d.verdict_ties || []),
      el('p', { class: 'muted small-text', text: D.foldsRows(d.n_folds) })));
    if (d.calibration) this.extras(box, d); else this.notes(box, d);
  }
}

let cycles = null;
/** The bundled drive cycles a component table may name, as `{name, text}` (fetched once, cached offline). */
async function bundledCycles() {
  if (!cycles) {
    cycles = await Promise.all(['udds.csv', 'hwfet.csv', 'us06.csv'].map(async (name) => {
      const res = await fetch('routes/' + name);
      if (!res.ok) throw new Error(`routes/${name}: ${res.status}`);
      return { name, text: await res.text() };
    }));
  }
  return cycles;
}
