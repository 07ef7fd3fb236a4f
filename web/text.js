// Every display text and number format of the page, in one place: the units
// the page converts to, the number formats, the vehicle form's labels, and
// the words and sentences of the diagnosis view (DIAG), the route editor
// (EDITOR) and the rest of the page (T): functions where a text has figures
// in it. No figure is computed here: the model answers in SI, this file only
// converts and formats. (The words the model writes itself, such as warning
// messages and verdict reasons, come with its answers.)

// ---------------------------------------------------------------- units (display only)

export const UNITS = {
  metric: {
    dist: { name: 'km', f: 1 / 1000 },
    distShort: { name: 'm', f: 1 },
    speed: { name: 'km/h', f: 3.6 },
    fuel: { name: 'L', key: 'fuel_l' },
  },
  us: {
    dist: { name: 'mi', f: 1 / 1609.344 },
    distShort: { name: 'ft', f: 1 / 0.3048 },
    speed: { name: 'mph', f: 1 / 0.44704 },
    fuel: { name: 'gal', key: 'fuel_gal' },
  },
};

// ---------------------------------------------------------------- number formats

// One formatter per number of digits: toLocaleString with options builds a
// new Intl.NumberFormat on every call (about a tenth of a vehicle change's
// time went there).
const FORMATS = new Map();
export function num(v, digits = 1) {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  let f = FORMATS.get(digits);
  if (!f) FORMATS.set(digits, f = new Intl.NumberFormat('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits }));
  return f.format(v);
}

/** m:ss.s, rounded to the tenth first so that 599.96 s is 10:00.0, not 9:60.0. */
export function duration(s) {
  if (!Number.isFinite(s)) return '–';
  const tenths = Math.round(s * 10);
  const m = Math.floor(tenths / 600);
  const r = (tenths - 600 * m) / 10;
  return `${m}:${r.toFixed(1).padStart(4, '0')}`;
}

/** kJ as kWh (the model answers in kJ). */
export const kwh = (kj) => kj / 3600;
/** A number without a “-0” when it rounds to zero. */
export const fix = (v, d) => { const t = num(v, d); return /^-0(\.0*)?$/.test(t) ? t.slice(1) : t; };

/** A fitted parameter (`ParamReport`) as `magnitude ± uncertainty unit`, to the decimals the diagnosis gives it (`digits`). */
export const paramText = (p) => `${fix(p.magnitude, p.digits)} ± ${num(p.uncertainty, p.digits)} ${p.unit}`;
/** A signed percentage as the Rust texts show it: a gap that rounds to zero is “+0.0 %”. */
export const pct = (v, d = 1) => { if (!Number.isFinite(v)) return '–'; const t = fix(v, d); return `${t.startsWith('-') ? '' : '+'}${t} %`; };
/** A count with thousands separators (link lengths). */
export const count = (v) => v.toLocaleString('en-US');
/** A file size in MB, one decimal. */
const mb = (bytes) => (bytes / 1048576).toFixed(1);

/**
 * Energy per distance as the page shows it for summary `s` in `units`
 * ('metric' | 'us'): in metric L/100 km for fuel, kWh/100 km for a BEV (or a
 * PHEV that burnt none); mpg and mpgge only in US units.
 */
export function economy(s, units) {
  if (units === 'metric') {
    if (s.l_per_100km != null) return `${num(s.l_per_100km, 1)} L/100 km`;
    return `${num(s.wh_per_km / 10, 1)} kWh/100 km`;
  }
  const parts = [];
  if (s.mpg != null) parts.push(`${num(s.mpg, 1)} mpg`);
  if (s.mpgge != null && s.powertrain !== 'conventional') parts.push(`${num(s.mpgge, 1)} mpgge`);
  return parts.join(' · ') || '–';
}

/** Litres in a US gallon (the fuel price is kept per litre). */
export const GAL_L = 3.785411784;
/**
 * The prices the cost column starts from, per unit system (the user sets
 * their own under Weighting): `kwh` per kWh from the grid, `l` per litre of
 * fuel, in € (metric) or $ (US). Round figures of late-2020s retail prices:
 * €0.30/kWh and €1.80/L (EU household electricity, petrol); $0.17/kWh and
 * $3.50/gal (US). Not data of the model: only an everyday scale.
 */
export const PRICES = { metric: { kwh: 0.30, l: 1.80 }, us: { kwh: 0.17, l: 3.50 / GAL_L } };

/**
 * CO₂ in everyday terms: what a young tree takes up in a day. US EPA,
 * Greenhouse Gas Equivalencies Calculator (its references): an urban tree
 * seedling grown for 10 years sequesters 0.060 metric ton CO₂, i.e. 60 kg
 * over 3652.5 days, 16.4 g a day.
 */
export const TREE_G_PER_DAY = 60000 / 3652.5;

// ---------------------------------------------------------------- names of the model's rows and modes

/** The energy balance's rows (`balance[].row`, crates/model/src/balance.rs), in the order the bars stack them. */
export const LOSS_NAMES = [
  ['road_load', 'Road load (at the wheels)'],
  ['grade', 'Climbing (at the wheels)'],
  ['friction_brake_loss', 'Friction brakes'],
  ['driveline_loss', 'Driveline'],
  ['transmission_loss', 'Transmission'],
  ['motor_loss', 'Motor'],
  ['accessory_load', 'Accessories'],
  ['battery_loss', 'Battery'],
  ['charging_loss', 'Charging'],
  ['engine_idle_loss', 'Engine idling'],
  ['engine_decel_loss', 'Engine decelerating'],
  ['engine_loss', 'Engine'],
  ['engine_start_loss', 'Engine starts'],
];

/**
 * The thesis' three PHEV modes (3.4.4.3, Fig 3-24) by their names in the
 * model (`phev::Mode::name`): `tick` on the plot's axis, `where` as the
 * diagnosis' where table names them.
 */
export const MODE_WORDS = {
  tick: { cd: 'CD', engine_loading: 'Eng. load', engine_efficiency: 'Eng. eff.' },
  where: { cd: 'CD (the battery alone)', engine_loading: 'Engine Loading (the engine also charges)', engine_efficiency: 'Engine Efficiency (the motor balances the engine)' },
};

/** The diagnosis' where-table groups and energy channels, by the model's names. */
export const DIAG_GROUPS = { regime: 'Driving regime', speed: 'Speed', acceleration: 'Acceleration', grade: 'Grade', mode: 'Hybrid mode', distance: 'Distance along the trip' };
export const DIAG_CHANNELS = { battery: 'battery terminal energy', fuel: 'fuel energy', fuel_and_battery: 'fuel-equivalent energy (fuel + 3 × battery)' };

// ---------------------------------------------------------------- the vehicle form

/**
 * The vehicle form's fields shown in the other unit system than the spec's
 * field name has, so that the form is in one system: by path and unit
 * system, [unit shown, factor from the spec's unit to it]. Constants: 1 lb =
 * 0.45359237 kg, 1 lbf = 4.4482216152605 N, 1 mph = 1.609344 km/h.
 */
const LBF_N = 4.4482216152605, MPH_KMH = 1.609344;
export const FIELD_UNITS = {
  'glider.mass_kg': { us: ['lb', 1 / 0.45359237] },
  'glider.etw_lb': { metric: ['kg', 0.45359237] },
  'glider.epa_a_lbf': { metric: ['N', LBF_N] },
  'glider.epa_b_lbf_per_mph': { metric: ['N/(km/h)', LBF_N / MPH_KMH] },
  'glider.epa_c_lbf_per_mph2': { metric: ['N/(km/h)²', LBF_N / MPH_KMH ** 2] },
  'driveline.n_per_v_rpm_per_mph': { metric: ['rpm/(km/h)', 1 / MPH_KMH] },
};

/** The vehicle form's fields (their paths in the spec): label and unit. */
export const FIELD_TEXT = {
  'glider.mass_kg': ['Test mass', 'kg'],
  'glider.etw_lb': ['Equivalent test weight (ETW)', 'lb'],
  'glider.epa_a_lbf': ['EPA coefficient A', 'lbf'],
  'glider.epa_b_lbf_per_mph': ['EPA coefficient B', 'lbf/mph'],
  'glider.epa_c_lbf_per_mph2': ['EPA coefficient C', 'lbf/mph²'],
  'driveline.driven_axle': ['Driven axle', ''],
  'driveline.wheel_radius_m': ['Wheel radius', 'm'],
  'driveline.final_drive': ['Final drive ratio', ''],
  'motor.max_torque_nm': ['Motor max torque', 'N·m'],
  'motor.base_speed_rpm': ['Motor base speed', 'rpm'],
  'motor.max_speed_rpm': ['Motor max speed', 'rpm'],
  'battery.chemistry': ['Battery type', ''],
  'battery.capacity_kwh': ['Battery capacity', 'kWh'],
  'battery.voc_v': ['Battery open-circuit voltage', 'V'],
  'battery.soc_initial_pct': ['Battery initial SOC', '%'],
  'battery.soc_min_pct': ['SOC lower limit (PHEV)', '%'],
  'battery.soc_max_pct': ['SOC upper limit (PHEV)', '%'],
  'transmission.gear_ratios': ['Gear ratios (comma separated)', ''],
  'engine.displacement_l': ['Engine displacement', 'L'],
  'engine.fuel': ['Fuel', ''],
  'engine.max_torque_nm': ['Engine max torque', 'N·m'],
  'engine.max_speed_rpm': ['Engine max speed', 'rpm'],
  'control.motor_position': ['Motor position', ''],
  'control.t_delay_s': ['Engine-off delay t_delay', 's'],
  'control.t_eng_extra_nm': ['Extra engine torque (Engine Loading)', 'N·m'],
  'control.t_eng_min_nm': ['Minimum engine torque', 'N·m'],
  'control.k_soc': ['SOC correction factor k_SOC', ''],
  'accessory_w': ['Accessory load', 'W'],
  'glider.ambient_c': ['Ambient temperature (road load; empty = 20 °C)', '°C'],
  'driveline.n_per_v_rpm_per_mph': ['Drive-shaft N/V', 'rpm/mph'],
  'driveline.torque_loss_nm': ['Driveline torque loss', 'N·m'],
  'glider.k_inertia': ['Rotating inertia factor', ''],
  'motor.peak_power_kw': ['Motor peak power', 'kW'],
  'battery.r_int_ohm': ['Battery internal resistance', 'Ω'],
  'battery.charger_efficiency': ['Charger efficiency', ''],
  'transmission.torque_loss_nm': ['Transmission torque loss', 'N·m'],
  'engine.idle_speed_rpm': ['Engine idle speed', 'rpm'],
  'engine.idle_power_kw': ['Engine idle power', 'kW'],
  'engine.start_energy_kj': ['Engine start energy', 'kJ'],
  'regen.fraction': ['Regenerative braking fraction', ''],
  'regen.max_power_kw': ['Regen max power', 'kW'],
};

// ---------------------------------------------------------------- the vehicles' friendly names

/**
 * The bundled presets by id: a friendly name and a generic type, for the
 * vehicle choice and event mode. The presets' own `name` (the thesis' or the
 * source's detail, e.g. "HEVT Camaro as a BEV (thesis Section 5 powertrain
 * variant)") stays one click away. A vehicle not listed here (imported, or a
 * preset added later) is shown by its own name.
 */
export const VEHICLE_NAMES = {
  'i3-2014': ['BMW i3 (2014)', 'Small EV'],
  'leaf-2013': ['Nissan Leaf (2013)', 'Small EV'],
  'camaro-bev': ['Chevrolet Camaro, electric', 'Sports car, electric'],
  'camry-2018': ['Toyota Camry (2018)', 'Midsize petrol'],
  'sonata-2013': ['Hyundai Sonata (2013)', 'Midsize petrol'],
  'fusion-2012': ['Ford Fusion V6 (2012)', 'Midsize petrol'],
  'chrysler300-2012': ['Chrysler 300 V6 (2012)', 'Large petrol'],
  'camaro-conv': ['Chevrolet Camaro, V8 (E85 fuel)', 'Sports car, petrol'],
  'volt-2012': ['Chevrolet Volt (2012)', 'Plug-in hybrid'],
  'camaro-phev': ['Chevrolet Camaro, plug-in hybrid', 'Plug-in hybrid'],
  'insight-2010': ['Honda Insight (2010)', 'Hybrid'],
};
/** The generic types in the order a vehicle choice would group them. */
export const VEHICLE_TYPES = ['Small EV', 'Sports car, electric', 'Midsize petrol', 'Large petrol', 'Sports car, petrol', 'Plug-in hybrid', 'Hybrid'];
const namesOf = (id) => (id ? VEHICLE_NAMES[id] || VEHICLE_NAMES[String(id).split(':')[0]] : null);
/** A vehicle's friendly name: `v` a spec or a preset (`id`, `name`); its own name if it has none. */
export const vehicleName = (v) => namesOf(v?.id)?.[0] || v?.name || '';
/** A vehicle's generic type ('Small EV', ...), or '' if it has none. */
export const vehicleType = (v) => namesOf(v?.id)?.[1] || '';

// ---------------------------------------------------------------- the diagnosis view (diagnose.js)

/** The diagnosis view's words; the figures in them come from the model's diagnosis. */
export const DIAG = {
  shaftHead: ['Side', 'Measured', 'Model', 'Gap on this side', 'Part of the battery gap', 'Verdict', 'Gap after on this side (held-out)'],
  whereHead: ['Where', 'Time (min:s)', 'Measured', 'Model', 'Gap', 'Share', 'Gap after the verdict’s correction (held-out)'],
  candidatesHead: ['#', 'Effect', 'Magnitude ± uncertainty', 'Lowers the held-out error by', 'Consistency (z)', 'Gap after, this candidate alone (held-out)', 'At bound'],
  rowsHead: ['Route', 'Quantity', 'Measured (kWh)', 'Model (kWh)', 'Corrected (kWh)', 'Gap', 'Gap after'],
  severalFiles: (n, calibrate) => (calibrate
    ? `${n} files chosen: choose trip files of the same car (CSV, joined for the calibration), or one log and its GPX track.`
    : `${n} files chosen: choose one trip file, or a log and its GPX track.`),
  notAPair: (names) => `${names.join(' and ')}: two files pair only as a log (CSV) and the GPX track of the same trip.`,
  tripUnreadable: (what, msg) => `${what}: its measured trip could not be read: ${msg}`,
  noCompact: (slot, msg) => `The ${slot === 'calibrate' ? 'calibration' : 'validation'} trip is not in the share link (its 1 Hz copy could not be made: ${msg}).`,
  tableNoValidation: 'A component table is diagnosed on its own rows: the validation trip is not used.',
  notRun: (what, msg) => `${what}: the diagnosis could not be run: ${msg}`,
  diagnosing: (file, vehicle) => `Diagnosing ${file} for ${vehicle}… `,
  stop: 'Stop',
  resultComing: (file) => `Diagnosing ${file}: the result appears here.`,
  empty: 'Upload a measured trip to see where the model and the car disagree, and which unmodelled effect explains the gap. The trip is diagnosed for the vehicle selected under Vehicle.',
  stoppedLead: 'Stopped: ',
  stopped: (file) => `the diagnosis of ${file} was stopped before it finished. `,
  again: 'Diagnose again',
  failedLead: 'Not diagnosed: ',
  failedHelp: 'Choose another vehicle or upload another file; your routes and vehicle are kept.',
  constantsOnly: (fromLink) => ` (its fitted constants only${fromLink ? ', from the link' : ''}: upload the trip to add trips to it or to calibrate another vehicle)`,
  addTrip: 'Add a trip',
  verdictNone: 'the model matches this measurement within its noise; no effect is needed.',
  verdictUnexplained: 'no candidate effect explains the gap well enough.',
  verdictWords: (words, others) => `${words || 'an effect the model does not include'}${others.length ? `, together with ${others.join(', ')}` : ''}.`,
  verdictTies: (ties, hint) => ` This trip cannot tell it apart from ${ties.join(' or ')}; ${hint || ''}.`,
  verdictLead: 'Verdict: ',
  dashThen: (words) => ` — ${words}`,
  fittedLead: 'Fitted: ',
  /** Fitted parameters, `text(p)` each one's `magnitude ± uncertainty`, and where each was fitted if `where` says. */
  params: (ps, text, where = []) => ps.map((p, i) => `${p.name} ${text(p)}${where[i] ? ` (${where[i]})` : ''}`).join('; '),
  /** The model's one sentence, as a sentence. */
  headline: (t) => `${t}.`,
  why: (reason) => `Why: ${reason}${/[.!?]$/.test(reason) ? '' : '.'}`,
  wayBackLead: 'With the way back: ',
  inParens: (t) => ` (${t})`,
  wayBackSame: ' — the two trips agree with this one.',
  wayBackOther: ' — the two trips together name this instead (below, Out and back).',
  shaftSide: { road: 'Road side: motor shaft energy (logged torque × speed)', powertrain: 'Powertrain side: battery energy on the logged shaft power' },
  sideCandidates: (label) => `${label} candidates`,
  shaftHelp: 'The log has the motor torque, so the gap is cut where the road ends: in front of the shaft, road load, mass, wind, tyres and regen; behind it, motor losses and accessories, fitted on the logged shaft power and so free of the road’s uncertainty. Energies in kJ; the two parts add up to the battery gap. An effect found behind the shaft is the verdict; one found in front of it comes second.',
  roadSide: 'Road side',
  powertrainSide: 'Powertrain side',
  measured: 'Measured',
  kwh3: (kj) => `${num(kwh(kj), 3)} kWh`,
  model: 'Model',
  gapBefore: 'Gap before: (measured − model) / measured',
  gapAfter: 'Whole-trip gap after the verdict’s correction (held-out)',
  gapAfterShaft: 'Whole-trip gap after the verdict’s fits on both sides of the motor shaft (held-out)',
  fromLink: 'Recomputed from the 1 Hz copy in the link (the original log is not in the link).',
  fromStorage: 'Recomputed from the 1 Hz copy saved in this browser (the original log is not kept).',
  distance: (m, u) => `${num(m * u.dist.f, 2)} ${u.dist.name}`,
  minutes: (s) => `${duration(s)} min`,
  ambient: (c) => `mean ambient ${num(c, 1)} °C`,
  tripFacts: (vehicle, facts) => ` · vehicle ${vehicle} · ${facts.join(' · ')}`,
  cumTitle: 'Cumulative energy (kWh) along the trip',
  timeAxis: 'time (min)',
  line: { measured: 'measured', model: 'model', corrected: 'model with the verdict’s correction', gap: 'measured − model', gapCorrected: 'measured − corrected model' },
  gapTitle: (window) => `Gap per ${window} s window (kJ), measured − model`,
  whereH: 'Where the gap is',
  shaftH: 'Split at the motor shaft',
  candidatesShaftH: 'Candidate effects for the whole gap, without the split at the shaft (best first; other fits than the verdict’s)',
  candidatesH: 'Candidate effects (best first)',
  foldsWindows: (folds, windows) => `Each effect is fitted on ${folds || 'several'} folds of the ${windows} windows and scored on the windows left out (held-out). “Lowers the held-out error” compares with the model as it is.`,
  discrepancy: (kj) => `of which the calibration’s discrepancy term: ${fix(kj, 0)} kJ`,
  whereHelp: 'Energies in kJ. The gap is measured − model; its share is of the whole trip’s gap; “gap after” is with the verdict’s correction, each stretch with the parameters fitted on the other folds (held-out).',
  verdictBadge: 'verdict',
  tieTitle: 'Scores within 5 % of the verdict: this trip cannot tell it apart from the verdict (e.g. rolling resistance and headwind at one steady speed)',
  tie: 'tie',
  magnitude: 'Magnitude',
  paramLead: (name) => `${name}: `,
  percent0: (v) => `${fix(v, 0)} %`,
  zTitle: 'Held-out gain per 60 s block ÷ its standard error: how consistently it predicts unseen stretches better (about 0 = no better than chance)',
  atBound: (which) => `at bound${which.length ? ` (${which.join(', ')})` : ''}`,
  calibratedLead: 'Calibrated first on ',
  stage: (p, text, again) => `${p.name} ${text}${p.at_bound ? ' (at bound)' : ''}${again ? ' on top of the first' : ''}`,
  noEffect: 'no effect needed',
  closing: (w) => `; its mean power error kept as ${w > 0 ? '+' : ''}${fix(w, 0)} W`,
  calibrationGap: (c) => ` — gap on that trip ${pct(c.gap_before_pct)} → ${pct(c.gap_after_pct)} (its noise: ±${num(Math.abs(c.noise_gap_pct), 1)} %). The diagnosis above starts from the calibrated car.`,
  shaftLead: 'For the split at the motor shaft: ',
  validatedLead: 'Validated on ',
  validation: (v) => `: measured ${num(kwh(v.measured_kj), 3)} kWh, model ${num(kwh(v.simulated_kj), 3)} kWh, with the verdict’s correction ${num(kwh(v.corrected_kj), 3)} kWh — gap ${pct(v.gap_before_pct)} → ${pct(v.gap_after_pct)}.`,
  byRegime: (rows) => ` By regime (kJ): ${rows.map((r) => `${r.regime} ${fix(r.residual_kj, 0)} → ${fix(r.residual_after_kj, 0)}`).join(', ')}.`,
  sentence: (t) => `${t[0].toUpperCase()}${t.slice(1)}.`,
  outAndBackLead: 'Out and back: ',
  outAndBackShaftLead: 'Out and back at the motor shaft (the logged torque): ',
  extrasH: 'Calibration and validation',
  notesH: 'Notes',
  downloadReport: 'Download the report (JSON)',
  downloadTrip: 'Download the trip (1 Hz CSV)',
  tableH: (file) => `Component measurement ${file}`,
  tableFacts: (vehicle, n) => `vehicle ${vehicle} · ${n} rows (energy per Appendix A row)`,
  rowsH: 'Row by row',
  foldsRows: (folds) => `Each effect is fitted on ${folds} folds of the rows and scored on the rows left out.`,
};

// ---------------------------------------------------------------- the route editor (editor.js)

export const EDITOR = {
  nameLabel: 'Route name',
  gradeLabel: 'Grade of the next drawn stretch, %',
  noStop: 'no stop',
  stopLabel: 'Stop at the end of the next drawn stretch, idle seconds',
  canvasLabel: (u) => `Speed limit against distance: drag left to right to add a stretch; height = speed limit (${u.speed.name})`,
  editH: 'Edit drawn route',
  drawH: 'Draw a route',
  name: 'Name ',
  help: (u) => `Drag across the plot to add a stretch: its width is the length, the height where you let go is the speed limit (snaps to 5 ${u.speed.name}). Grade and stop apply to the next stretch you draw; edit any stretch in the table below.`,
  nextGrade: 'Next stretch grade (%) ',
  stopAtEnd: 'Stop at its end (idle s) ',
  quickAdd: 'Quick add: ',
  speed: (v, u) => `${v} ${u.speed.name}`,
  addStretch: 'Add stretch',
  addHill: 'Add hill (+4 % / −4 %, 800 m each)',
  update: 'Update route',
  add: 'Add route',
  cancel: 'Cancel',
  yAxis: (u) => `speed limit (${u.speed.name})`,
  stretchTitle: (i, s, u) => `#${i + 1}: ${num(s.length_m * u.dist.f, 2)} ${u.dist.name} at ${num(s.speed_limit_mps * u.speed.f, 0)} ${u.speed.name}, grade ${s.grade_pct} %`,
  stopTitle: (idle) => `stop, idle ${idle} s`,
  dragging: (p, u) => `${num(p.len * u.dist.f, 2)} ${u.dist.name} @ ${num(p.v * u.speed.f, 0)} ${u.speed.name}`,
  hint: 'drag here to draw the first stretch',
  tableHead: (u) => ['#', `Length (${u.distShort.name})`, `Limit (${u.speed.name})`, 'Grade (%)', 'Stop at end', 'Idle (s)', ''],
  ofStretch: (label, i) => `${label} of stretch ${i + 1}`,
  length: 'Length',
  limit: 'Speed limit',
  grade: 'Grade',
  stopOf: (i) => `Stop at the end of stretch ${i + 1}`,
  idle: 'Idle seconds',
  up: (i) => `Move stretch ${i + 1} up`,
  del: (i) => `Delete stretch ${i + 1}`,
  driven: (route, n, u) => `Driven: ${num(route.distance_m * u.dist.f, 2)} ${u.dist.name} in ${num(route.time_s / 60, 1)} min (${n} nodes).`,
  elevation: 'Elevation',
  elevationAxis: (u) => `elevation (${u.distShort.name})`,
  elevationLine: 'elevation',
};

// ---------------------------------------------------------------- the page's words

export const T = {
  // messages and the modules
  dismissError: 'Dismiss the error', dismiss: 'Dismiss', dismissNotice: 'Dismiss the notice', ok: 'OK',
  restarted: (what, msg, kept) => `${what} stopped with an internal error (${msg}). It has been restarted; ${kept} are kept.`,
  model: 'The model', modelKept: 'your routes and vehicle',
  diagModule: 'The diagnosis and GPX module', diagKept: 'your trips, routes and vehicle',
  workerFailed: (why) => `The diagnosis module could not be loaded (${why || 'the worker failed to start'}).`,
  superseded: 'superseded by a newer diagnosis',
  cannotStart: (msg) => `The page could not start: ${msg}`,
  tooLarge: (f) => `${f.name}: the file is ${mb(f.size)} MB; at most 50 MB.`,
  inFile: (file, msg) => `${file}: ${msg}`,

  // the vehicle
  requiredInputs: 'Required inputs',
  advancedInputs: 'Advanced overrides (empty = model default)',
  fieldDefault: 'default',
  fieldLabel: (label, unit) => label + (unit ? ` (${unit})` : ''),
  fieldRequired: (path) => `Vehicle field \`${path}\`: a value is required.`,
  presetOption: (p) => (vehicleType(p) ? `${vehicleType(p)}: ${vehicleName(p)}` : p.name),
  variantOption: (p, v) => `   ${vehicleName(p)} — variant ${v}`,
  /** The group a preset's option belongs in (for an optgroup per generic type; '' = none). */
  presetGroup: (p) => vehicleType(p),
  importedOption: 'Imported vehicle',
  importFirst: 'To compare your own vehicle, choose its JSON file with “Import JSON…” (a file as “Export JSON” writes: start from a preset, export it and edit it). Until then the preset stays selected.',
  imported: (name) => `Imported: ${name}`,
  vehicleDesc: (spec, changed) => `${vehicleName(spec) !== spec.name ? `${vehicleName(spec)} (${vehicleType(spec)}) — ` : ''}${spec.name} — ${spec.powertrain.toUpperCase()}${changed ? `, ${changed} input${changed > 1 ? 's' : ''} changed from the preset` : ''}.`,
  vehicleTooLarge: (name) => `${name}: a vehicle file is at most 1 MB.`,
  socRange: (v) => `Initial SOC: expected 0 to 100 %, got ${v}.`,

  // routes
  routeDefault: 'Route',
  drawnDefault: 'Drawn route',
  copyOf: (name) => name + ' (copy)',
  numbered: (base, k) => `${base} (${k})`,
  bundledFailed: (file, status) => `Bundled route \`${file}\` could not be loaded (HTTP ${status}).`,
  bundledListFailed: 'The list of bundled routes could not be loaded.',
  noRoutes: 'No routes yet: draw one, upload a file or add a bundled route.',
  routeNameLabel: (i) => `Name of route ${i + 1}`,
  routeKind: { drawn: 'drawn', bundled: 'bundled', uploaded: 'uploaded', map: 'map' },
  routeFacts: (kind, r, u) => `${kind} · ${num(r.distance_m * u.dist.f, 2)} ${u.dist.name} · ${duration(r.time_s)} min · ${r.nodes.length} nodes`
    + (r.search ? ` · search estimate ${num(r.search.estimate_kj, 0)} kJ vs simulated ${num(r.search.energy_kj, 0)} kJ (Δ ${r.search.delta_pct >= 0 ? '+' : ''}${num(r.search.delta_pct, 2)} %, ${r.search.vehicle})` : ''),
  // The routes panel's map (map.js).
  mapOpen: 'Find routes on a map…',
  mapClose: 'Close the map',
  mapLabel: (name) => `Road map of ${name}: click to set the origin, then the destination; drag to pan, wheel or pinch to zoom`,
  mapAttribution: '© OpenStreetMap contributors',
  mapLoading: 'Loading the road network…',
  mapFailed: (msg) => `The road network could not be loaded (${msg}).`,
  mapHelp: 'Click the map to set the origin (A), then the destination (B); drag a marker to move it. Or type them: a place of the list, or a point as LON, LAT.',
  mapFrom: 'From', mapTo: 'To',
  mapPointHint: 'place or LON, LAT',
  mapPoint: (lon, lat) => `${lon.toFixed(5)}, ${lat.toFixed(5)}`,
  mapFind: 'Find routes',
  mapFinding: 'Searching…',
  mapPickBoth: 'Pick an origin and a destination first.',
  mapEnd: (e) => (e === null ? '—' : e.place ? `${e.place} (vertex ${e.vertex}, ${num(e.vertex_m, 0)} m away)` : `vertex ${e.vertex}`),
  mapChosen: (a, b) => `From ${T.mapEnd(a)} to ${T.mapEnd(b)}`,
  mapFound: (n, same, pareto) => `Added ${n} route${n === 1 ? '' : 's'} to the comparison${same ? ` (${same} found twice, added once)` : ''}.`
    + (pareto ? ` ${pareto} time–energy trade-off${pareto === 1 ? '' : 's'} listed below the map.` : ''),
  mapRouteName: (kind, weight, objective, a, b, index) => `${kind === 'fastest' ? 'Fastest' : kind === 'least' ? 'Least ' + ({ energy: 'energy', ghg: 'GHG', peu: 'PEU' }[objective] || objective) : kind === 'weighted' ? `Best at ${weight.toFixed(2)}` : `Pareto ${index}`} ${a}→${b}`,
  mapParetoToggle: 'All time–energy trade-offs',
  mapParetoTitle: (n, objective) => `${n} route${n === 1 ? '' : 's'} that no other beats in both time and ${({ energy: 'energy', ghg: 'GHG', peu: 'PEU' }[objective] || objective)} (dashed on the map), fastest first:`,
  mapParetoRow: (r) => `${duration(r.time_s)} min, ${num(r.distance_m / 1000, 2)} km, ${num(r.energy_kj, 0)} kJ`,
  mapParetoAdd: 'Add to the comparison',
  mapParetoAddLabel: (i) => `Add trade-off ${i + 1} to the comparison`,
  mapParetoIn: (name) => `in the comparison as ${name}`,
  mapNetwork: (name, uploaded) => `Road network: ${name}${uploaded ? ' (uploaded: not in a share link)' : ' (bundled)'}.`,
  mapUploadFolder: 'Open a RouteE Compass dataset: its folder',
  mapUploadFiles: 'or its files',
  mapUploadHelp: 'A RouteE Compass dataset: vertices-compass.csv, edges-compass.csv, edges-grade-enumerated.txt and edges-posted-speed-enumerated.txt, .gz or not; road classes, headings and the edges’ geometry when present.',
  mapUploading: 'Reading the dataset…',
  mapUploaded: (name, v, e) => `Opened ${name}: ${count(v)} vertices, ${count(e)} edges.`,
  mapUploadFailed: (msg) => `The dataset could not be opened: ${msg}`,
  mapGunzip: (file, msg) => `${file}: cannot decompress (${msg})`,
  mapBackToBundled: 'Back to downtown Denver',
  linkUploadedNetwork: ' An uploaded road network is not in the link: its routes travel as their nodes (ranked and broken down, not drawn on the map).',
  edit: 'Edit', duplicate: 'Duplicate', csv: 'CSV', json: 'JSON', remove: 'Remove',
  duplicateLabel: (name) => `Duplicate ${name}`,
  downloadLabel: (name, fmt) => `Download ${name} as ${fmt}`,
  removeLabel: (name) => `Remove ${name}`,
  outlineLabel: (name) => `Track outline of ${name}`,
  routeGone: 'That route has been removed meanwhile.',
  howRead: 'How this file was read',

  // results
  /** The ranking's column headings by data-k (crates/model's summary fields they show). */
  col: {
    rank: 'Rank', route: 'Route',
    energy: () => 'Energy (kWh)',
    time: () => 'Time (min:s)',
    distance: (u) => `Distance (${u.dist.name})`,
    ghg: () => 'CO₂ (kg)',
    soc: () => 'Arrives with',
    cost: (u, units) => `Cost (${units === 'us' ? '$' : '€'})`,
    economy: (u, units) => (units === 'us' ? 'Economy (mpg)' : 'Per 100 km'),
    wh: () => 'Wh/mi',
    fuel: (u) => `Fuel (${u.fuel.name})`,
    grid: () => 'From the grid (kWh)',
    soccorr: () => 'SOC-corrected fuel (kWh)',
    peu: () => 'Petroleum (kWh)',
    score: 'Score (0 = best)',
  },
  /** The headings' explanations (their title). */
  colTitle: {
    energy: 'The energy the route costs this car: fuel for a combustion car, electricity from the grid for an electric one (a plug-in hybrid: both)',
    ghg: 'Greenhouse gas, well to wheel (producing the fuel or the electricity, and burning it), in kg of CO₂ equivalent',
    soc: 'The battery’s state of charge at the end of the route',
    cost: 'The energy’s cost at the prices set under Weighting',
    soccorr: 'Fuel plus the fuel that would restore the battery’s charge (thesis Eq 3-81)',
    peu: 'Petroleum energy used, well to wheel',
    score: 'How the route ranks: 0 is the best; otherwise its weighted excess over the least energy and the shortest time among the drivable routes, as fractions (weight × energy excess + (1 − weight) × time excess)',
  },
  moreColumns: 'More columns', fewerColumns: 'Fewer columns',
  scoreNote: 'Score: how the ranking orders the routes at this weighting. 0 is the best; 0.10 is, e.g., 10 % more energy than the least with the slider at “least energy”, or 10 % more time than the shortest at “fastest”, mixed in between. A route the car cannot drive gets no rank.',
  rank: (n) => (n === null || n === undefined ? '–' : `#${n}`),
  theBest: 'the best',
  /** A route against the ranking's first (`Ranked::energy_vs_best_pct`, `time_vs_best_s`). */
  vsBest: (r) => `${r.energy_vs_best_pct < -0.5 ? '−' : '+'}${num(Math.abs(r.energy_vs_best_pct), 0)} % energy, ${Math.abs(r.time_vs_best_s) < 30 ? 'same time' : `${r.time_vs_best_s > 0 ? '+' : '−'}${num(Math.abs(r.time_vs_best_s) / 60, 0)} min`}`,
  /** Why the model cannot drive a route (`Summary::not_drivable`), in the page's units. */
  notDrivable: (nd, u) => (nd.why === 'battery_empty'
    ? `Not drivable: the battery runs empty ${num(nd.at_m * u.dist.f, 1)} ${u.dist.name} in`
    : `Not drivable: needs more power than this car has (from ${num(nd.at_m * u.dist.f, 1)} ${u.dist.name} in)`),
  onlyDrivable: (vehicle, route) => `For the ${vehicle}: only ${route} is drivable; the model cannot drive it on the others (see the ranking).`,
  noneDrivable: (vehicle) => `For the ${vehicle}: the model cannot drive any of these routes (see the ranking).`,
  socArrive: (pctv) => `${num(pctv, 0)} %`,
  socEmpty: 'empty',
  money: (v, units) => (units === 'us' ? `$${num(v, 2)}` : `€${num(v, 2)}`),
  priceKwh: (units) => `Electricity (${units === 'us' ? '$' : '€'}/kWh)`,
  priceFuel: (units) => `Fuel (${units === 'us' ? '$/gal' : '€/L'})`,
  co2Everyday: (g) => `≈ what a young tree takes up in ${num(g / TREE_G_PER_DAY, 0)} days`,
  co2Note: (route, g) => `${route}: ${num(g / 1000, 2)} kg CO₂ ≈ what a young tree takes up in ${num(g / TREE_G_PER_DAY, 0)} days (US EPA: 60 kg in its first 10 years).`,
  differentLengths: (lo, hi, u) => `These routes differ greatly in length (${num(lo * u.dist.f, 1)} to ${num(hi * u.dist.f, 1)} ${u.dist.name}): check that they start and end at the same places; if they do not, the ranking compares different trips rather than ways of making one.`,
  weightValue: (w) => `${w.toFixed(2)} — ${w < 0.34 ? 'mostly time' : w > 0.66 ? 'mostly energy' : 'balanced'}`,
  warning: (w, u) => `: ${w.message}, at most ${num(w.worst, 1)}; from ${num(w.first_distance_m * u.dist.f, 2)} ${u.dist.name} in (${duration(w.first_time_s)} min), for ${w.steps} step${w.steps === 1 ? '' : 's'} of the route.`,
  noteEnd: (note) => `: ${note}.`,
  /** A summary's `unbalanced` (charge balancing did not converge) in words. */
  unbalanced: (s) => `charge balancing did not converge: SOC ${num(s.soc_initial_pct, 2)} % → ${num(s.soc_final_pct, 2)} %; the energy includes ${s.unbalanced === 'grid_recharge' ? 'the grid energy to recharge the difference' : 'the SOC correction'}`,
  addRoutes: 'Add routes to compare.',
  breakdownTitle: 'Energy at the wheels and every loss, kWh (net over the route)',
  kwhUnit: 'kWh',
  xDistance: (u) => `distance (${u.dist.name})`,
  speedPlot: (u) => `Speed (${u.speed.name})`,
  elevationPlot: (u) => `Elevation (${u.distShort.name})`,
  tractivePlot: 'Tractive power (kW)', kw: 'kW',
  socPlot: 'Battery state of charge (%)', percent: '%',
  gearPlot: 'Gear', gear: 'gear',
  modePlot: 'Hybrid mode', mode: 'mode',

  // the share link and storage
  twoRoutesCalled: (name) => `Two routes are called “${name}”.`,
  notOpened: (what, msg) => `${what} could not be opened: ${msg} Your current comparison is unchanged.`,
  couldNotOpen: (what, msg) => `${what} could not be opened: ${msg}`,
  thisLink: 'This link',
  savedComparison: 'The comparison saved in this browser',
  defaultComparison: 'The default comparison',
  linkLength: (len) => `${count(len)} characters.`,
  copied: (ok, len) => `${ok ? 'Copied' : 'Select the link above and copy it'}: ${count(len)} characters.`,
  cannotSimplify: (len) => `The link is ${count(len)} characters, more than the 16 KB a link may have, and no uploaded route can be simplified (drawn and bundled routes are already short). Remove routes to share this comparison.`,
  simplifiedRoute: (name, o, r, u) => `“${name}”: ${o.nodes.length} → ${r.nodes.length} nodes, distance ${num(o.distance_m * u.dist.f, 3)} → ${num(r.distance_m * u.dist.f, 3)} ${u.dist.name}, time ${duration(o.time_s)} → ${duration(r.time_s)}`,
  simplified: (k, msgs) => `To fit the share link under 16 KB, uploaded routes were simplified (1 node in ${k} kept, plus every stop): ${msgs.join('; ')}. The results below are for the simplified routes.`,
  cannotShare: 'This comparison cannot be shared by link: even with the uploaded routes reduced to their stops it needs more than 16 KB. Download the routes (CSV) and share the files instead.',
  /** What the share link carries of the diagnosis `sh` (its shareable part), at `level` of 'full' | 'trip' | 'none'. */
  diagLinkInfo({ level, len, fullLen, keep, sh, calibrated }) {
    const n = count;
    const kept = keep === 'full' ? ' (this browser keeps it for a reload)' : keep === 'trip' ? ' (this browser keeps the measured trip for a reload)' : ' (it is too long for this browser to keep for a reload, too)';
    if (level === 'none') return `This diagnosis is not in the share link: with its 1 Hz trip the link would be ${n(fullLen)} characters, more than the 16 KB a link may have. Share the file instead${kept}.`;
    const what = sh.measured.kind === 'table' ? 'the component table’s text' : 'this trip as a 1 Hz copy (speed, grade and measured power per second)';
    // Without its trip, a calibration goes in as its fitted constants.
    const constants = calibrated ? ', with the calibration’s fitted constants (it opens calibrated as here)' : '';
    if (level === 'trip') {
      const both = sh.calibrate && sh.validate;
      const dropped = [sh.calibrate && 'calibration trip', sh.validate && 'validation trip'].filter(Boolean).join(' and ');
      return `The share link (${n(len)} characters) carries ${what}${constants}, but not the ${dropped} ${both ? 'themselves' : 'itself'}: with ${both ? 'them' : 'it'} it would be ${n(fullLen)} characters, more than 16 KB. Share ${both ? 'those files' : 'that file'} too${sh.calibrate ? ' (to calibrate another vehicle with it)' : ''}.`;
    }
    const extras = [sh.calibrate && 'the calibration trip', sh.validate && 'the validation trip'].filter(Boolean);
    const opened = sh.stopped ? 'opened elsewhere or after a reload, it is there stopped, to be diagnosed with one click' : 'opened elsewhere, the diagnosis is recomputed from it';
    return `The share link (${n(len)} characters) carries ${what}${extras.length ? ` and ${extras.join(' and ')}, as 1 Hz copies too` : ''}${constants}; ${opened}.`;
  },

  // event mode
  loading: 'Loading…',
  notShown: 'This comparison could not be shown',
  eventTitle: 'Which route is greener for your car?',
  eventMapTitle: 'On real roads: the eco route against the fast route',
  eventMapVerdict: (saved, longer, car) => `${Number.isFinite(saved) ? `${fix(saved, 1)} % ${saved >= 0 ? 'less' : 'more'} energy` : 'No energy figure'} for ${fix(Math.abs(longer), 1)} % ${longer >= 0 ? 'more' : 'less'} time, for the ${car}.`,
  eventMapSame: (car) => `For the ${car} the fastest route is also the least-energy one.`,
  eventMapRoutes: (fast, eco, car) => `${fast} against ${eco}, both found for the ${car}.`,
  eventMapOther: (car, saved, longer) => `The same two routes for the ${car}: ${Number.isFinite(saved) ? `${fix(saved, 1)} % ${saved >= 0 ? 'less' : 'more'} energy` : 'no energy figure'} for ${fix(Math.abs(longer), 1)} % ${longer >= 0 ? 'more' : 'less'} time.`,
  /** `names` the routes, `vehicle` the presented car's friendly name. */
  eventSubtitle: (names, vehicle) => `${names.length > 1 ? `${names.slice(0, -1).join(', ')} or ${names[names.length - 1]}` : names[0]} — for the ${vehicle}`,
  /** How the slides rank: the slider `w` and the objective. */
  eventRankedBy: (w, objective) => {
    const what = { energy: 'energy', ghg: 'greenhouse gas', peu: 'petroleum use' }[objective] || 'energy';
    if (w <= 0) return 'Ranked by travel time alone.';
    if (w >= 1) return `Ranked by ${what} alone.`;
    return `Ranked by ${what} and travel time, weighed ${Math.round(w * 100)} : ${Math.round((1 - w) * 100)}.`;
  },
  eventHelp: 'The slides move on by themselves. Touch, click or press a key to pause; arrows or the buttons go back and forth.',
  eventCarTitle: (name) => `For the ${name}`,
  eventAbout: 'About this car',
  eventAboutText: (modelName, type, powertrain) => `${type ? `${type}. ` : ''}The model runs: ${modelName} (${{ bev: 'battery electric', phev: 'plug-in hybrid', conventional: 'combustion engine' }[powertrain] || powertrain}).`,
  eventBest: 'Best for this car',
  eventEnergy: (s) => `${num(kwh(s.energy_kj), 2)} kWh`,
  eventEnergyNum: (s) => num(kwh(s.energy_kj), 2), eventEnergyUnit: ' kWh',
  eventTime: (s, u) => `${num(s.time_s / 60, 1)} min · ${num(s.distance_m * u.dist.f, 1)} ${u.dist.name}`,
  eventGhg: (s) => `${num(s.ghg_g, 0)} g CO₂e`,
  /** The answer above the page: the car, and its best route against the runner-up (`rank::Versus`). */
  answer: (vehicle, v) => `For the ${vehicle}: ${T.eventVerdict(v.best, v.other, v.energy_saved_pct, v.time_longer_s / 60)}`,
  /** The first two of a ranking compared: `de` energy saved in %, `dt` time difference in min. */
  eventVerdict: (best, other, de, dt) => `${best} uses ${num(Math.abs(de), 0)} % ${de >= 0 ? 'less' : 'more'} energy than ${other} and ${Math.abs(dt) < 0.05 ? 'takes about the same time' : `takes ${num(Math.abs(dt), 1)} min ${dt >= 0 ? 'longer' : 'less'}`}.`,
  eventBreakdown: (name) => `Where the energy goes — ${name}`,
  eventBarsTitle: 'Energy at the wheels and every loss, kWh over the route',
  eventSegment: (name, v) => `${name}: ${num(v, 2)} kWh`,
  eventKwhUnit: (v) => `${num(v, 2)} kWh`,
  eventSummary: 'Does the car change the answer?',
  eventVehicle: 'Car', eventGreener: 'Best route',
  eventKwhHead: (route) => `${route} (kWh)`,
  eventKwh: (kj) => num(kwh(kj), 2),
  /** `rows`: [{name, best}] per car. */
  eventCarsVerdict: (rows) => {
    const by = new Map();
    for (const r of rows) by.set(r.best, [...(by.get(r.best) || []), r.name]);
    if (by.size === 1) return `Here every car takes the same route: ${rows[0].best}.`;
    const list = (ns) => (ns.length > 1 ? `${ns.slice(0, -1).join(', ')} and the ${ns[ns.length - 1]}` : ns[0]);
    return `Yes: ${[...by].map(([route, ns]) => `${route} for the ${list(ns)}`).join('; ')}.`;
  },
  loopPlaying: 'Playing', loopPaused: 'Paused for now', loopHeld: 'Paused',
  loopPlay: '▶ Play', loopPause: '❚❚ Pause',
  fullscreen: 'Full screen', exitFullscreen: 'Leave full screen',
  fullscreenFallback: 'Full screen is not available here: press F11 (or your browser’s full-screen key).',
  slidePos: (at, n) => `${at + 1} / ${n}`,
};
