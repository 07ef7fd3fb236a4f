// The vehicle panel: the preset choice, the imported vehicle, the form of
// Table H-1 inputs, the initial SOC, charge balancing and the model's form.
// The model checks every spec (`check_vehicle`); this file only edits it.

import { el, clear, $, download, isObj } from './dom.js';
import { T, FIELD_TEXT, FIELD_UNITS } from './text.js';
import { state, derived, MAX_VEHICLE_FILE } from './state.js';
import { call } from './engine.js';
import { showError, clearError, showNotice } from './messages.js';

/** The checked spec of `vehicle` ({preset, overrides} or {custom}); throws with the model's message. */
export function specFor(vehicle) {
  if (vehicle.custom) return call('check_vehicle', vehicle.custom);
  const base = call('preset', vehicle.preset);
  return call('check_vehicle', call('merge_vehicle', base, vehicle.overrides));
}

// The form's fields, in order (labels and units in text.js FIELD_TEXT): `choices` the
// model's names, `list` comma separated numbers, `optional` may be empty, `adv` advanced.
const FIELDS = [
  ['glider.mass_kg'],
  ['glider.etw_lb'],
  ['glider.epa_a_lbf'],
  ['glider.epa_b_lbf_per_mph'],
  ['glider.epa_c_lbf_per_mph2'],
  ['driveline.driven_axle', { choices: ['fwd', 'rwd', 'awd'] }],
  ['driveline.wheel_radius_m', { optional: true }],
  ['driveline.final_drive', { optional: true }],
  ['motor.max_torque_nm'],
  ['motor.base_speed_rpm', { optional: true }],
  ['motor.max_speed_rpm', { optional: true }],
  ['battery.chemistry', { choices: ['li-ion', 'nimh'] }],
  ['battery.capacity_kwh'],
  ['battery.voc_v'],
  ['battery.soc_initial_pct'],
  ['battery.soc_min_pct', { optional: true }],
  ['battery.soc_max_pct', { optional: true }],
  ['transmission.gear_ratios', { list: true }],
  ['engine.displacement_l'],
  ['engine.fuel', { choices: ['gasoline', 'e10', 'e85', 'b20'] }],
  ['engine.max_torque_nm', { optional: true }],
  ['engine.max_speed_rpm', { optional: true }],
  ['control.motor_position', { choices: ['post', 'pre'] }],
  ['control.t_delay_s'],
  ['control.t_eng_extra_nm'],
  ['control.t_eng_min_nm'],
  ['control.k_soc', { optional: true }],
  ['accessory_w', { optional: true, adv: true }],
  ['glider.ambient_c', { optional: true, adv: true }],
  ['driveline.n_per_v_rpm_per_mph', { optional: true, adv: true }],
  ['driveline.torque_loss_nm', { optional: true, adv: true }],
  ['glider.k_inertia', { optional: true, adv: true }],
  ['motor.peak_power_kw', { optional: true, adv: true }],
  ['battery.r_int_ohm', { optional: true, adv: true }],
  ['battery.charger_efficiency', { optional: true, adv: true }],
  ['transmission.torque_loss_nm', { optional: true, adv: true }],
  ['engine.idle_speed_rpm', { optional: true, adv: true }],
  ['engine.idle_power_kw', { optional: true, adv: true }],
  ['engine.start_energy_kj', { optional: true, adv: true }],
  ['regen.fraction', { optional: true, adv: true }],
  ['regen.max_power_kw', { optional: true, adv: true }],
];

const getPath = (o, path) => path.split('.').reduce((a, k) => (a == null ? undefined : a[k]), o);
function setPath(o, path, v) {
  const ks = path.split('.');
  let cur = o;
  for (const k of ks.slice(0, -1)) { if (!isObj(cur[k])) cur[k] = {}; cur = cur[k]; }
  if (v === undefined) delete cur[ks[ks.length - 1]];
  else cur[ks[ks.length - 1]] = v;
}

const countLeaves = (o) => Object.values(o || {}).reduce((n, v) => n + (isObj(v) ? countLeaves(v) : 1), 0);

let changed = () => {}; // the page's reaction to a new vehicle (set by wireVehicle)

function renderVehicleForm() {
  const spec = derived.spec;
  const form = clear($('#vehicle-form'));
  const basic = el('fieldset', {}, el('legend', { text: T.requiredInputs }));
  const adv = el('fieldset', {}, el('legend', { text: T.advancedInputs }));
  for (let [path, o = {}] of FIELDS) {
    const [label, specUnit] = FIELD_TEXT[path];
    // Shown in the page's unit system (text.js FIELD_UNITS), kept in the spec's unit.
    const [unit, f] = FIELD_UNITS[path]?.[state.units] || [specUnit, 1];
    o = { ...o, f };
    const top = path.split('.')[0];
    if (path.includes('.') && !(top in spec) && top !== 'regen') continue;
    const id = 'vf-' + path.replace(/\./g, '-');
    const v = getPath(spec, path);
    let input;
    if (o.choices) input = el('select', { id, name: path }, o.choices.map((c) => el('option', { value: c, text: c })));
    else input = el('input', { id, name: path, type: o.list ? 'text' : 'number', step: 'any', inputmode: 'decimal', placeholder: o.optional ? T.fieldDefault : '' });
    input.value = v === undefined ? '' : o.list ? v.join(', ') : typeof v === 'number' && f !== 1 ? String(+(v * f).toPrecision(6)) : String(v);
    input.addEventListener('change', () => onVehicleField(path, input, o));
    (o.adv ? adv : basic).append(el('label', { for: id, class: 'field' }, el('span', { text: T.fieldLabel(label, unit) }), input));
  }
  form.append(basic, adv);
}

function onVehicleField(path, input, o) {
  clearError();
  const raw = input.value.trim();
  let v;
  if (raw === '') {
    if (!o.optional) { showError(T.fieldRequired(path)); input.setAttribute('aria-invalid', 'true'); return; }
    v = undefined;
  } else if (o.choices) v = raw;
  else if (o.list) v = raw.split(/[,;\s]+/).filter(Boolean).map(Number);
  else v = Number(raw) / (o.f || 1);
  const next = structuredClone(derived.spec);
  setPath(next, path, v);
  if (isObj(next.regen) && !Object.keys(next.regen).length) delete next.regen;
  try {
    const checked = call('check_vehicle', next);
    input.removeAttribute('aria-invalid');
    setVehicleSpec(checked);
  } catch (e) {
    input.setAttribute('aria-invalid', 'true');
    showError(e.message);
  }
}

function setVehicleSpec(next) {
  if (state.vehicle.custom) state.vehicle = { custom: next };
  else {
    const base = call('preset', state.vehicle.preset);
    state.vehicle = { preset: state.vehicle.preset, overrides: call('vehicle_patch', base, next) };
  }
  derived.spec = next;
  renderVehicle(false);
  changed();
}

/** Shows `state.vehicle` and its spec; `form`: the inputs' form too. */
export function renderVehicle(form = true) {
  const spec = derived.spec;
  const sel = $('#vehicle-select');
  sel.value = state.vehicle.custom ? '__custom' : state.vehicle.preset;
  const custom = sel.querySelector('option[value="__custom"]');
  custom.hidden = !state.vehicle.custom;
  if (state.vehicle.custom) custom.textContent = T.imported(spec.name);
  const n = state.vehicle.custom ? 0 : countLeaves(state.vehicle.overrides);
  $('#vehicle-desc').textContent = T.vehicleDesc(spec, n);
  const electric = spec.powertrain !== 'conventional';
  $('#soc-box').hidden = !electric;
  $('#cb-label').hidden = spec.powertrain !== 'phev';
  const soc = $('#soc-input');
  soc.value = state.soc === null ? '' : String(state.soc);
  soc.placeholder = spec.battery ? String(spec.battery.soc_initial_pct) : '';
  $('#cb-input').checked = state.chargeBalance;
  $('#model-form').value = state.model;
  if (form) renderVehicleForm();
}

/** Fills the preset choice with the checked presets (engine `presets`). */
export function fillPresets(presets) {
  const sel = $('#vehicle-select');
  for (const p of presets) {
    sel.append(el('option', { value: p.id, text: T.presetOption(p) }));
    for (const v of p.variants) sel.append(el('option', { value: `${p.id}:${v}`, text: T.variantOption(p, v) }));
  }
  sel.append(el('option', { value: '__custom', hidden: true, text: T.importedOption }));
}

/** The panel's controls; `onChange()` runs after every change of the vehicle or its options. */
export function wireVehicle(onChange) {
  changed = onChange;
  $('#vehicle-select').addEventListener('change', (e) => {
    clearError();
    if (e.target.value === '__custom') {
      // Nothing imported yet: say how, and keep the preset.
      if (!state.vehicle.custom) { e.target.value = state.vehicle.preset; showNotice(T.importFirst); }
      return;
    }
    try {
      const vehicle = { preset: e.target.value, overrides: {} };
      derived.spec = specFor(vehicle);
      state.vehicle = vehicle;
    } catch (err) { showError(err.message); renderVehicle(false); return; }
    renderVehicle(); changed();
  });
  $('#vehicle-reset').addEventListener('click', () => {
    clearError();
    if (state.vehicle.custom) return;
    state.vehicle = { preset: state.vehicle.preset, overrides: {} };
    derived.spec = specFor(state.vehicle); renderVehicle(); changed();
  });
  // In the page's form, so that the file runs as here (in the CLI, or imported again).
  $('#vehicle-export').addEventListener('click', () => download(`${derived.spec.id || 'vehicle'}.json`, JSON.stringify(call('spec_in_form', derived.spec, state.model), null, 2) + '\n'));
  $('#vehicle-file').addEventListener('change', async (e) => {
    clearError();
    const f = e.target.files[0];
    e.target.value = '';
    if (!f) return;
    try {
      if (f.size > MAX_VEHICLE_FILE) throw new Error(T.vehicleTooLarge(f.name));
      const s = call('parse_vehicle', f.name, await f.text());
      state.vehicle = { custom: s }; derived.spec = s;
      // The file runs in its own form, as the CLI runs it (no `model.form`: the default).
      state.model = s.model?.form === 'thesis' ? 'thesis' : 'default';
    } catch (err) { showError(err.message); return; }
    renderVehicle(); changed();
  });
  $('#soc-input').addEventListener('change', (e) => {
    clearError();
    const v = e.target.value.trim();
    if (v !== '' && !(Number(v) >= 0 && Number(v) <= 100)) { showError(T.socRange(v)); return; }
    state.soc = v === '' ? null : Number(v); changed();
  });
  $('#cb-input').addEventListener('change', (e) => { state.chargeBalance = e.target.checked; changed(); });
  $('#model-form').addEventListener('change', (e) => { clearError(); state.model = e.target.value; changed(); });
}
