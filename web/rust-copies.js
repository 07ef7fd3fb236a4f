// JS copies of Rust logic, kept in one place until the model exports them
// (JS should never re-implement Rust: each entry names the Rust function it
// copies and the wasm export that would replace it). Until then, each must
// do exactly what its Rust original does.

import { num, fix } from './text.js';

export const isObj = (o) => o !== null && typeof o === 'object' && !Array.isArray(o);

/**
 * Copy of `vehicle::merge` (crates/model/src/vehicle.rs; RFC 7386-style: objects merge
 * recursively, `null` removes, anything else replaces), on a copy of `base`.
 * Would be: `merge_vehicle(base: &str, patch: &str) -> Result<String, JsError>`.
 */
export function merge(base, over) {
  const out = structuredClone(base);
  for (const [k, v] of Object.entries(over || {})) {
    if (v === null) delete out[k];
    else if (isObj(v) && isObj(out[k])) out[k] = merge(out[k], v);
    else out[k] = structuredClone(v);
  }
  return out;
}

/**
 * The inverse of `vehicle::merge`: the patch that takes `base` to `cur` (no
 * Rust original yet). Would be: `vehicle_patch(base: &str, cur: &str) -> Result<String, JsError>`
 * (with `merge(base, patch) == cur` tested on the Rust side).
 */
export function diff(base, cur) {
  const out = {};
  for (const k of new Set([...Object.keys(base), ...Object.keys(cur)])) {
    if (!(k in cur)) { out[k] = null; continue; }
    if (isObj(base[k]) && isObj(cur[k])) {
      const d = diff(base[k], cur[k]);
      if (Object.keys(d).length) out[k] = d;
    } else if (JSON.stringify(base[k]) !== JSON.stringify(cur[k])) out[k] = structuredClone(cur[k]);
  }
  return out;
}

/**
 * `s` as the model runs it in `form`: thesis sets `model.form`; default
 * leaves it out (a spec without one runs the default form). Sub-models an
 * imported vehicle sets apart (`model.motor`, ...) stay as it sets them.
 * Near-copy of `VehicleSpec::in_form` (crates/model/src/vehicle.rs), which differs: it
 * resets the sub-models and always writes the form. Would be:
 * `spec_in_form(spec: &str, form: &str) -> Result<String, JsError>` with these semantics.
 */
export function inForm(s, form) {
  const { form: _, ...subs } = s.model || {};
  const model = form === 'thesis' ? { ...subs, form } : subs;
  const out = { ...s };
  if (Object.keys(model).length) out.model = model; else delete out.model;
  return out;
}

/**
 * Copy of `diagnosis::digits_for` (crates/diagnosis/src/lib.rs): digits for
 * `magnitude ± uncertainty`, two significant digits of the uncertainty.
 */
export function digitsFor(mag, unc) {
  const ref = Number.isFinite(unc) && unc > 0 ? unc : Math.abs(mag);
  if (!(ref > 0)) return 2;
  return Math.max(0, Math.min(4, 1 - Math.floor(Math.log10(ref))));
}

/**
 * Copy of `ParamReport::text` (crates/diagnosis/src/lib.rs), but with the page's
 * thousands separators (`num`) and without its `trim_end`. Would be a
 * `text: String` field on the serialized `ParamReport` (no export needed), or
 * `param_text(param: &str) -> Result<String, JsError>`.
 */
export function paramText(p) {
  const d = digitsFor(p.magnitude, p.uncertainty);
  return `${fix(p.magnitude, d)} ± ${num(p.uncertainty, d)} ${p.unit}`;
}

/**
 * Charge balancing that ended without converging (`charge_balanced` false), in
 * words: copy of `unbalanced` in src/bin/ecoroute/simulate.rs (the CLI; it writes `->`
 * where the page writes `→`, and `{:.2}` without thousands separators). The route
 * starts and ends at different SOCs and the energy carries the difference (grid
 * energy if depleted, the SOC-corrected fuel if charged). Would be: an
 * `unbalanced: Option<String>` on the serialized `Summary` (moved from the CLI
 * into the library), no export needed.
 */
export function unbalanced(s) {
  if (s.charge_balanced !== false) return null;
  const how = s.battery_internal_net_kj >= 0 ? 'the grid energy to recharge the difference' : 'the SOC correction';
  return `charge balancing did not converge: SOC ${num(s.soc_initial_pct, 2)} % → ${num(s.soc_final_pct, 2)} %; the energy includes ${how}`;
}
