// The page's state, in one store: `state` is the comparison as the user set
// it (what a link and localStorage carry, with the view shown); `derived` is
// what the model made of it (the checked vehicle spec and the last answers).
// Every module reads and writes these two objects; no module keeps a copy.

export const STORE_KEY = 'ecoroute.state';
/** The most characters a share link may have. */
export const LINK_LIMIT = 16 * 1024;
/** The largest route or trip file read (T.tooLarge says it). */
export const MAX_UPLOAD = 50 * 1024 * 1024;
/** The largest vehicle file read (T.vehicleTooLarge says it). */
export const MAX_VEHICLE_FILE = 1048576;

/** The comparison a first visit opens. */
export const DEFAULT = { routes: [{ kind: 'bundled', file: 'town1.csv', name: 'Town 1' }, { kind: 'bundled', file: 'bypass1.csv', name: 'Bypass 1' }], vehicle: { preset: 'camaro-bev', overrides: {} }, weight: 0.5, objective: 'energy', soc: null, chargeBalance: false, units: 'metric', model: 'default', price: null };
/** The presets event mode compares when it opens without a link. */
export const EVENT_PRESETS = ['camaro-bev', 'camaro-conv', 'camaro-phev'];

/**
 * The comparison. Routes carry their nodes; `vehicle` is {preset, overrides} or {custom};
 * `model` the model's form, 'default' or 'thesis' (crates/model/src/model.rs), set on the spec the model runs (`inForm`);
 * `price` the user's energy prices for the cost column, {kwh: per kWh, l: per litre} in € or $ by the units, or null (text.js PRICES).
 */
export const state = { routes: [], vehicle: { preset: 'camaro-bev', overrides: {} }, weight: 0.5, objective: 'energy', soc: null, chargeBalance: false, units: 'metric', model: 'default', view: 'compare', price: null };

/**
 * What the model made of `state`: `spec` the effective vehicle spec, without the form (the presets
 * have none); `result` the last evaluate response; `ranking` the last ranking of it.
 */
export const derived = { spec: null, result: null, ranking: null };
