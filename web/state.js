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

/**
 * The comparison a first visit opens: three ways across one town (routes/demo/README.md) for a
 * midsize petrol car, for which the longer, steady ring road wins; for an EV the short stop-and-go
 * way through the centre wins, and with the slider at "fastest" the motorway wins for every car.
 */
export const DEFAULT = {
  routes: [{ kind: 'bundled', file: 'centre.csv', name: 'Through the centre' }, { kind: 'bundled', file: 'ring-road.csv', name: 'Ring road' }, { kind: 'bundled', file: 'motorway.csv', name: 'Motorway' }],
  vehicle: { preset: 'camry-2018', overrides: {} }, weight: 0.5, objective: 'energy', soc: null, chargeBalance: false, units: 'metric', model: 'default', price: null,
};
/** The cars event mode also compares the presented routes for (a small EV, a midsize petrol car, a plug-in hybrid): the car changes the answer. */
export const EVENT_PRESETS = ['i3-2014', 'camry-2018', 'volt-2012'];

/**
 * The comparison. Routes carry their nodes; `vehicle` is {preset, overrides} or {custom};
 * `model` the model's form, 'default' or 'thesis' (crates/model/src/model.rs), set on the spec the model runs (`spec_in_form`);
 * `price` the user's energy prices for the cost column, {kwh: per kWh, l: per litre} in € or $ by the units, or null (text.js PRICES).
 */
export const state = { routes: [], vehicle: { preset: 'camaro-bev', overrides: {} }, weight: 0.5, objective: 'energy', soc: null, chargeBalance: false, units: 'metric', model: 'default', view: 'compare', price: null };

/**
 * What the model made of `state`: `spec` the effective vehicle spec, without the form (the presets
 * have none); `result` the last evaluate response; `ranking` the last ranking of it.
 */
export const derived = { spec: null, result: null, ranking: null };
